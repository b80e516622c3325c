//! Properties of intent recognition on arbitrary input: reading any text never panics (a
//! sample or an error naming its line), and every method keeps its decision until told, names
//! only open objects, and reports one status per object.

use grove_agents::intent::{read_track_text, HandSample, Method, Target};
use nalgebra::Vector3;
use proptest::prelude::*;

fn point() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -0.2..0.5f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn any_text_reads_or_names_a_line(text in "(\\PC{0,40}\n){0,5}") {
        match read_track_text(&text) {
            Ok(samples) => prop_assert!(samples.windows(2).all(|w| w[0].t <= w[1].t)),
            Err(e) => prop_assert!(e.to_string().starts_with("track line "), "{}", e),
        }
    }

    #[test]
    fn decisions_stay_until_done(
        objects in prop::collection::vec(point(), 1..6),
        hands in prop::collection::vec(point(), 1..60),
        method in prop::sample::select(Method::ALL.to_vec()),
        done_at in 0usize..60,
    ) {
        let targets: Vec<Target> = objects
            .iter()
            .enumerate()
            .map(|(i, p)| Target::new(format!("o{i}"), *p))
            .collect();
        let mut r = method.recognizer(targets.clone());
        let mut decided: Option<usize> = None;
        let mut done = vec![false; targets.len()];
        for (k, h) in hands.iter().enumerate() {
            let now = r.observe(&HandSample { t: k as f64 / 30.0, hand: *h });
            if let Some(before) = decided {
                prop_assert_eq!(now, Some(before));
            }
            if let Some(i) = now {
                prop_assert!(i < targets.len() && !done[i]);
            }
            decided = now;
            let status = r.status();
            prop_assert_eq!(status.len(), targets.len());
            prop_assert!(status.iter().filter(|s| s.started).count() <= 1);
            if k == done_at {
                if let Some(i) = now {
                    r.mark_done(i);
                    done[i] = true;
                    decided = None;
                    prop_assert!(r.status()[i].done && r.started().is_none());
                }
            }
        }
    }
}
