//! `deforma study ball-speed` finds the speed at which the ball starts to pass through the
//! net (SPEC.md, report item 3): with its default values, a `bounced` row followed by a
//! `passed_through` row, every slower row held or turned back and every faster row passing.

mod common;

use common::deforma_json as study;

#[test]
fn ball_speed_study_finds_the_pass_through_speed() {
    let v = study(&["study", "ball-speed", "--json"]);
    assert_eq!(v["study"], "ball-speed");
    assert_eq!(v["key"], "ball.velocity");
    let rows = v["rows"].as_array().expect("rows");
    assert!(rows.len() >= 4, "the default study has several speeds");
    let speeds: Vec<f64> = rows
        .iter()
        .map(|r| r["value"].as_f64().expect("speeds are numbers"))
        .collect();
    assert!(
        speeds.windows(2).all(|w| w[0] < w[1]),
        "default speeds rise: {speeds:?}"
    );
    let outcomes: Vec<&str> = rows
        .iter()
        .map(|r| r["outcome"].as_str().expect("outcome"))
        .collect();
    let k = outcomes
        .windows(2)
        .position(|w| w == ["bounced", "passed_through"])
        .unwrap_or_else(|| panic!("no bounced row followed by a passed_through row: {outcomes:?}"));
    assert!(
        outcomes[..=k].iter().all(|&o| o != "passed_through")
            && outcomes[k + 1..].iter().all(|&o| o == "passed_through"),
        "one pass-through speed separates the rows: {outcomes:?} at {speeds:?}"
    );
    // The study's net is unbreakable: the pass is the contact springs failing to turn the ball
    // back, not a tear, and the ball touched the net on the way.
    for r in rows {
        assert_eq!(r["broken"], 0, "{r}");
        assert!(r["max_contacts"].as_u64().unwrap_or(0) > 0, "{r}");
        for field in ["max_deflection", "rest_time"] {
            assert!(r.get(field).is_some(), "row has {field}: {r}");
        }
    }
}
