//! Demonstration CSV + sidecar (`splice_lfd::demo::Demonstration::parse`).
//!
//! Input: the CSV bytes, then (after the first NUL byte, if any) the sidecar JSON bytes.
//! Invariants: the result is `Ok` or an error with a message; an `Ok` demonstration satisfies
//! the documented invariants (≥ 2 samples, strictly increasing finite times, finite values,
//! one value per channel per sample); writing it and reading it back gives the same
//! demonstration bit for bit, with the objects in the sidecar and, where the writer accepts
//! them, in `obj.<name>.x/.y/.z` columns.
#![no_main]

use libfuzzer_sys::fuzz_target;
use splice_fuzz::{all_finite, check_message, split_nul};
use splice_lfd::demo::{Demonstration, ObjectStorage};

fn reread(demo: &Demonstration, storage: ObjectStorage) -> Option<Demonstration> {
    let (csv, sidecar) = match demo.to_csv(storage) {
        Ok(files) => files,
        // The columnar writer refuses objects it cannot hold (orientation, > 3 coordinates).
        Err(e) if storage == ObjectStorage::Columns => {
            check_message(&e);
            return None;
        }
        Err(e) => panic!("a parsed demonstration does not write: {e}"),
    };
    match Demonstration::parse(
        demo.source(),
        csv.as_bytes(),
        sidecar.as_deref().map(str::as_bytes),
    ) {
        Ok(back) => Some(back),
        Err(e) => panic!(
            "a written demonstration ({storage:?}) does not read back: {e}\n{csv}\n{sidecar:?}"
        ),
    }
}

fuzz_target!(|data: &[u8]| {
    let (csv, sidecar) = split_nul(data);
    let demo = match Demonstration::parse("fuzz.csv", csv, sidecar) {
        Ok(demo) => demo,
        Err(e) => return check_message(&e),
    };
    let n = demo.len();
    assert!(n >= 2, "{n} samples");
    assert!(all_finite(demo.times()));
    assert!(
        demo.times().windows(2).all(|w| w[0] < w[1]),
        "times not increasing"
    );
    assert!(!demo.channels().is_empty());
    assert_eq!(demo.channels().len(), demo.channel_names().len());
    for c in demo.channels() {
        assert_eq!(c.len(), n);
        assert!(all_finite(c));
    }
    for o in demo.objects() {
        assert!(
            !o.position.is_empty() && all_finite(&o.position),
            "object {}",
            o.name
        );
    }
    let back = reread(&demo, ObjectStorage::Sidecar);
    assert_eq!(back.as_ref(), Some(&demo), "sidecar round trip");
    if let Some(back) = reread(&demo, ObjectStorage::Columns) {
        assert_eq!(back, demo, "columns round trip");
    }
});
