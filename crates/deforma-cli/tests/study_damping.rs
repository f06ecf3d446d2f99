//! `deforma study damping` shows report item 9: with kd = 0 the net never rests, the rest time
//! falls as kd rises, and a kd past the explicit stability limit of dt = 1 ms misbehaves — its
//! run is a row with outcome "error", not a crash of the study.

mod common;

#[test]
fn rest_times_fall_as_damping_rises() {
    let v = common::deforma_json(&["study", "damping", "--json"]);
    let rows = v["rows"].as_array().expect("rows");
    let kd: Vec<f64> = rows.iter().map(|r| r["value"].as_f64().unwrap()).collect();
    assert!(
        kd.windows(2).all(|w| w[0] < w[1]),
        "default kd rise: {kd:?}"
    );
    assert_eq!(kd[0], 0.0, "the default study includes kd = 0");
    assert!(
        rows[0]["rest_time"].is_null(),
        "kd = 0 never rests: {}",
        rows[0]
    );
    let ran: Vec<(f64, f64)> = rows
        .iter()
        .zip(&kd)
        .filter(|(r, &k)| k > 0.0 && r["outcome"] != "error")
        .map(|(r, &k)| {
            (
                k,
                r["rest_time"]
                    .as_f64()
                    .unwrap_or_else(|| panic!("kd {k} rests within the run: {r}")),
            )
        })
        .collect();
    assert!(ran.len() >= 4, "several damped runs: {ran:?}");
    for w in ran.windows(2) {
        assert!(w[1].1 < w[0].1, "rest time falls as kd rises: {ran:?}");
    }
    // The highest kd goes past the explicit limit (about kd < 2 m / (8 dt) = 25 for a
    // structural node with 4 springs) and diverges: an error row with the simulator's message.
    let last = rows.last().unwrap();
    assert_eq!(last["outcome"], "error", "{last}");
    // Divergence detection (issue 7) stops it when its energy passes the scene's budget,
    // before it reaches NaN; either message says the run blew up.
    let err = last["error"].as_str().unwrap_or("");
    assert!(
        err.contains("diverged") || err.contains("non-finite"),
        "{last}"
    );
    assert!(last["rest_time"].is_null() && last["max_deflection"].is_null());
}
