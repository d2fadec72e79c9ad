//! `replay.html` in a real browser: `splice reproduce --report` writes a replay of a Katana skill
//! in a scene whose box the GP-only motion hits, and Debian's headless Chromium opens it offline.
//! The page reports its state in `<body data-…>` (status, step, load time, the arm's box on
//! screen), read back with `--dump-dom`; console output is read from Chromium's log. The test
//! fails (never skips) when Chromium is missing: `.ci/run` installs it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{scratch, splice};

/// Debian's Chromium.
const CHROMIUM: &str = "/usr/bin/chromium";
/// Viewport of the screenshots (CSS pixels at scale 1).
const WIDTH: u32 = 900;
/// See [`WIDTH`].
const HEIGHT: u32 = 640;
/// The page's background colour.
const BACKGROUND: [u8; 3] = [0xf4, 0xf4, 0xf1];

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn run(args: &[&str]) -> String {
    let out = splice().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "splice {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// What Chromium printed and how it ended.
struct Run {
    ok: bool,
    stdout: String,
    stderr: String,
}

/// Runs Chromium headless, offline, with a fresh profile; kills it after a minute. Its output
/// goes to files (a pipe nobody reads while waiting would fill up and stall a large DOM dump).
fn chromium(dir: &Path, tag: &str, extra: &[String], url: &str) -> (Run, Duration) {
    assert!(
        Path::new(CHROMIUM).exists(),
        "{CHROMIUM} is missing: the replay test needs Debian's chromium \
         (`apt-get install -y chromium`, as .ci/run does)"
    );
    let profile = dir.join(format!("profile-{tag}"));
    let _ = std::fs::remove_dir_all(&profile);
    let mut cmd = Command::new(CHROMIUM);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--force-device-scale-factor=1",
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(url)
    .stdin(Stdio::null())
    .stdout(std::fs::File::create(dir.join(format!("{tag}.stdout"))).unwrap())
    .stderr(std::fs::File::create(dir.join(format!("{tag}.stderr"))).unwrap());
    let start = Instant::now();
    let mut child = cmd.spawn().unwrap();
    let deadline = start + Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            child.kill().unwrap();
            panic!("chromium did not finish within 60 s on {url}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let ok = child.wait().unwrap().success();
    let took = start.elapsed();
    let _ = std::fs::remove_dir_all(&profile);
    let read = |ext: &str| {
        String::from_utf8_lossy(&std::fs::read(dir.join(format!("{tag}.{ext}"))).unwrap())
            .into_owned()
    };
    let run = Run {
        ok,
        stdout: read("stdout"),
        stderr: read("stderr"),
    };
    (run, took)
}

/// Lines of the page's console in Chromium's log (the page itself logs nothing, so any such
/// line — an uncaught exception, an error, a warning — is a failure).
fn console_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// The `<body …>` tag of the page after it has run.
struct Dom {
    body: String,
    text: String,
}

impl Dom {
    fn attr(&self, name: &str) -> Option<&str> {
        let key = format!("{name}=\"");
        let at = self.body.find(&key)? + key.len();
        let end = at + self.body[at..].find('"')?;
        Some(&self.body[at..end])
    }

    fn arm_box(&self) -> [u32; 4] {
        let b: Vec<u32> = self
            .attr("data-arm-box")
            .unwrap()
            .split(',')
            .map(|v| {
                v.parse::<i64>()
                    .unwrap()
                    .clamp(0, i64::from(WIDTH.max(HEIGHT))) as u32
            })
            .collect();
        [b[0], b[1], b[2].min(WIDTH - 1), b[3].min(HEIGHT - 1)]
    }
}

fn url(page: &Path, fragment: &str) -> String {
    format!("file://{}#{fragment}", page.display())
}

fn dump_dom(dir: &Path, page: &Path, fragment: &str) -> (Dom, Duration) {
    dump_dom_after(dir, page, fragment, None)
}

/// The DOM after load, or after `virtual_ms` of virtual time (animation frames run).
fn dump_dom_after(
    dir: &Path,
    page: &Path,
    fragment: &str,
    virtual_ms: Option<u32>,
) -> (Dom, Duration) {
    let mut flags = vec![
        format!("--window-size={WIDTH},{HEIGHT}"),
        "--dump-dom".into(),
    ];
    flags.extend(virtual_ms.map(|ms| format!("--virtual-time-budget={ms}")));
    let (out, took) = chromium(dir, "dom", &flags, &url(page, fragment));
    let stderr = &out.stderr;
    assert!(out.ok, "chromium --dump-dom failed: {stderr}");
    assert_eq!(
        console_lines(stderr),
        Vec::<&str>::new(),
        "the page wrote to the console"
    );
    let text = out.stdout;
    let at = text.find("<body").expect("a <body> in the DOM");
    let end = at + text[at..].find('>').unwrap();
    (
        Dom {
            body: text[at..=end].to_owned(),
            text,
        },
        took,
    )
}

/// An RGB screenshot at `fragment`.
fn screenshot(dir: &Path, page: &Path, fragment: &str, file: &Path) -> Vec<[u8; 3]> {
    let (out, _) = chromium(
        dir,
        "shot",
        &[
            format!("--window-size={WIDTH},{HEIGHT}"),
            format!("--screenshot={}", file.display()),
            "--virtual-time-budget=3000".into(),
        ],
        &url(page, fragment),
    );
    let stderr = &out.stderr;
    assert!(out.ok, "chromium --screenshot failed: {stderr}");
    assert_eq!(
        console_lines(stderr),
        Vec::<&str>::new(),
        "the page wrote to the console"
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(file).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (WIDTH, HEIGHT));
    let channels = info.color_type.samples();
    assert!(channels >= 3, "colour screenshot");
    buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

fn differs(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(&b).any(|(x, y)| x.abs_diff(*y) > 24)
}

/// The replay's payload, read back from the page.
fn payload(html: &str) -> serde_json::Value {
    let start = html.find("id=\"payload\"").unwrap();
    let open = start + html[start..].find('>').unwrap() + 1;
    let close = open + html[open..].find("</script>").unwrap();
    serde_json::from_str(&html[open..close]).unwrap()
}

fn katana_replay(dir: &Path, mode: &str) -> PathBuf {
    let demos = dir.join("demos");
    run(&[
        "demos",
        "--task",
        "grasp-and-empty",
        "--count",
        "4",
        "--seed",
        "1",
        "--out",
        s(&demos),
    ]);
    let files: Vec<String> = (1..=4)
        .map(|i| demos.join(format!("demo{i}.csv")).display().to_string())
        .collect();
    let skill = dir.join("skill.json");
    let mut args = vec!["learn"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--robot", "katana", "-T", "60", "-o", s(&skill)]);
    run(&args);
    // A box between the cup and the trash, where the carried cup passes.
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects": [{"name": "cup", "position": [0.47, 0.19, 0.0]},
                        {"name": "trash", "position": [0.49, -0.17, 0.0]}],
            "obstacles": [{"name": "box", "shape": {"box": {"half_extents": [0.04, 0.04, 0.08]}},
                           "position": [0.42, 0.02, 0.16]}],
            "table_height": 0.0}"#,
    )
    .unwrap();
    let report = dir.join("report");
    let out = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "-o",
        s(&dir.join("traj.csv")),
        "--report",
        s(&report),
        "--mode",
        mode,
    ]);
    assert!(out.contains("replay.html"), "{out}");
    report.join("replay.html")
}

#[test]
fn replay_plays_the_katana_in_headless_chromium() {
    let dir = scratch("replay-chromium");
    let page = katana_replay(&dir, "gp");
    let html = std::fs::read_to_string(&page).unwrap();
    // Self-contained and small.
    assert!(html.len() < 2_000_000, "{} bytes", html.len());
    for needle in [
        "http://",
        "https://",
        "<script src",
        "<link",
        "url(",
        "@import",
    ] {
        assert!(
            !html.contains(needle),
            "the page refers outside itself: {needle}"
        );
    }
    let p = payload(&html);
    assert_eq!(p["format"], "splice-replay");
    let mode = &p["modes"][0];
    let steps = mode["times"].as_array().unwrap().len();
    assert_eq!(steps, 60);
    let contacts = mode["contacts"].as_array().unwrap();
    assert!(!contacts.is_empty(), "the GP-only motion hits the box");
    assert!(contacts.iter().all(|c| c["obstacle"] == "box"));
    let hit = contacts[contacts.len() / 2]["step"].as_u64().unwrap() as usize;
    let link = contacts[contacts.len() / 2]["link"].as_str().unwrap();

    // Three times: the start, a step where the arm touches the box, the end.
    let times = [0, hit, steps - 1];
    let mut shots = Vec::new();
    let mut boxes = Vec::new();
    for &step in &times {
        let fragment = format!("step={step}");
        let (dom, took) = dump_dom(&dir, &page, &fragment);
        assert_eq!(dom.attr("data-status"), Some("ok"), "{}", dom.body);
        assert_eq!(dom.attr("data-step"), Some(step.to_string().as_str()));
        let load: f64 = dom.attr("data-load-ms").unwrap().parse().unwrap();
        assert!(
            load < 2000.0,
            "the page took {load} ms to draw (browser: {took:?})"
        );
        eprintln!("step {step}: drawn {load} ms after navigation, chromium ran {took:?}");
        let banner = format!("contact at step {step}: {link} touches box");
        assert_eq!(
            dom.text.contains(&banner),
            step == hit,
            "banner at step {step}"
        );
        boxes.push(dom.arm_box());
        let file = dir.join(format!("replay-{step}.png"));
        shots.push(screenshot(&dir, &page, &fragment, &file));
    }
    for (shot, &step) in shots.iter().zip(&times) {
        let drawn = shot.iter().filter(|&&px| differs(px, BACKGROUND)).count();
        let share = drawn as f64 / shot.len() as f64;
        assert!(
            share > 0.2,
            "step {step}: only {:.1} % of the view is drawn",
            100.0 * share
        );
        let colours: std::collections::HashSet<_> = shot.iter().collect();
        assert!(colours.len() > 50, "step {step}: {} colours", colours.len());
    }
    // Without a step in the fragment it plays: after 3 s of virtual time it is past step 0.
    let (dom, _) = dump_dom_after(&dir, &page, "", Some(3000));
    assert_eq!(dom.attr("data-status"), Some("ok"), "{}", dom.body);
    let playing: usize = dom.attr("data-step").unwrap().parse().unwrap();
    assert!(playing > 0, "still at step 0 after 3 s of play");
    // A payload of another version is refused in the page, visibly, not drawn wrong.
    let future = dir.join("future.html");
    std::fs::write(
        &future,
        html.replacen("\"version\":1,", "\"version\":99,", 1),
    )
    .unwrap();
    let (out, _) = chromium(&dir, "future", &["--dump-dom".into()], &url(&future, ""));
    assert!(
        out.stdout
            .contains("data-status=\"error: payload version 99"),
        "{}",
        out.stdout
    );

    // The arm moves: its box on screen changes, and the pixels inside the two boxes differ.
    for (a, b) in [(0, 1), (1, 2), (0, 2)] {
        assert_ne!(boxes[a], boxes[b], "the arm did not move on screen");
        let (ba, bb) = (boxes[a], boxes[b]);
        let (x0, y0) = (ba[0].min(bb[0]), ba[1].min(bb[1]));
        let (x1, y1) = (ba[2].max(bb[2]), ba[3].max(bb[3]));
        let mut changed = 0;
        for y in y0..=y1 {
            for x in x0..=x1 {
                let i = (y * WIDTH + x) as usize;
                changed += usize::from(differs(shots[a][i], shots[b][i]));
            }
        }
        let area = ((x1 - x0 + 1) * (y1 - y0 + 1)) as usize;
        assert!(
            changed > area / 10 && changed > 500,
            "steps {} and {}: {changed} of {area} pixels changed where the arm is",
            times[a],
            times[b]
        );
        // Outside both boxes (and away from the header and its step counter), the scene stays.
        let still = (y1 + 1..HEIGHT)
            .flat_map(|y| (0..WIDTH).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                differs(
                    shots[a][(y * WIDTH + x) as usize],
                    shots[b][(y * WIDTH + x) as usize],
                )
            })
            .count();
        let below = ((HEIGHT - y1 - 1) * WIDTH) as usize;
        assert!(
            still < below / 4 + 1,
            "steps {} and {}: {still} of {below} pixels below the arm changed",
            times[a],
            times[b]
        );
    }
}

#[test]
fn hybrid_replay_shows_both_motions_and_only_the_gp_one_touches() {
    let dir = scratch("replay-hybrid");
    let page = katana_replay(&dir, "hybrid");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(html.len() < 2_000_000, "{} bytes", html.len());
    let p = payload(&html);
    let modes = p["modes"].as_array().unwrap();
    let labels: Vec<_> = modes.iter().map(|m| m["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["GP only", "hybrid"]);
    // The splicer's world: the GP-only motion hits the box, the spliced one touches nothing,
    // and both carry the cup from the same step.
    assert!(!modes[0]["contacts"].as_array().unwrap().is_empty());
    assert_eq!(modes[1]["contacts"], serde_json::json!([]));
    assert_eq!(modes[0]["carried"], modes[1]["carried"]);
    assert_eq!(modes[1]["carried"]["name"], "cup");
    let kinds: std::collections::HashSet<_> = modes[1]["kinds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["kept", "planned"].into_iter().collect());
    // It opens: the hybrid motion with the GP-only ghost, in the transfer.
    let mid = modes[1]["times"].as_array().unwrap().len() / 2;
    let (dom, _) = dump_dom(&dir, &page, &format!("step={mid}&mode=1"));
    assert_eq!(dom.attr("data-status"), Some("ok"), "{}", dom.body);
    assert!(
        dom.text.contains("· hybrid"),
        "the step line names the motion"
    );
}
