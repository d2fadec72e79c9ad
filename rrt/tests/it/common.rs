//! Shared helpers: the problem files copied from `../shared/problems/`.

use splice_rrt::ProblemFile;

/// Every problem file shipped with the tests, as (file name, text).
pub(crate) fn problem_texts() -> Vec<(&'static str, &'static str)> {
    vec![
        (
            "cspace_2d_open",
            include_str!("../problems/cspace_2d_open.json"),
        ),
        (
            "cspace_2d_cluttered",
            include_str!("../problems/cspace_2d_cluttered.json"),
        ),
        (
            "cspace_2d_narrow",
            include_str!("../problems/cspace_2d_narrow.json"),
        ),
        (
            "cspace_3d_vampsphere",
            include_str!("../problems/cspace_3d_vampsphere.json"),
        ),
        (
            "cspace_6d_open",
            include_str!("../problems/cspace_6d_open.json"),
        ),
        (
            "cspace_6d_cluttered",
            include_str!("../problems/cspace_6d_cluttered.json"),
        ),
        (
            "cspace_6d_narrow",
            include_str!("../problems/cspace_6d_narrow.json"),
        ),
        (
            "cspace_7d_open",
            include_str!("../problems/cspace_7d_open.json"),
        ),
        (
            "cspace_7d_cluttered",
            include_str!("../problems/cspace_7d_cluttered.json"),
        ),
        (
            "cspace_7d_narrow",
            include_str!("../problems/cspace_7d_narrow.json"),
        ),
        (
            "robot_panda_sphere_cage",
            include_str!("../problems/robot_panda_sphere_cage.json"),
        ),
    ]
}

/// The C-space problems, parsed.
pub(crate) fn cspace_files() -> Vec<ProblemFile> {
    problem_texts()
        .into_iter()
        .map(|(n, t)| ProblemFile::from_json_str(t).unwrap_or_else(|e| panic!("{n}: {e}")))
        .filter(|f| f.kind == splice_rrt::ProblemKind::Cspace)
        .collect()
}
