//! `deforma study integrator` runs every integrator; one that fails (here: the explicit schemes
//! with a damping past their stability limit at dt = 1 ms) is a row with outcome "error" and
//! the simulator's message, and the study still succeeds with a row per integrator.

mod common;

use deforma::scene::Integrator;

#[test]
fn a_failing_integrator_is_an_error_row() {
    let v = common::deforma_json(&[
        "study",
        "integrator",
        "--set",
        "net.damping=60",
        "--set",
        "net.break_force=inf",
        "--duration",
        "1",
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|r| r["value"].as_str().unwrap()).collect();
    let all: Vec<&str> = Integrator::ALL.iter().map(|i| i.name()).collect();
    assert_eq!(
        names, all,
        "a row per integrator, in Integrator::ALL's order"
    );
    // kd = 60 on an unbreakable net is past the explicit limit dt < 2 m / (8 kd) ~ 0.4 ms for a
    // 4-spring node: every explicit scheme diverges, and each is an error row with the
    // simulator's message naming the step.
    for name in ["explicit-euler", "symplectic-euler", "rk4"] {
        let r = rows.iter().find(|r| r["value"] == name).unwrap();
        assert_eq!(r["outcome"], "error", "{r}");
        let msg = r["error"].as_str().unwrap();
        // Divergence detection (issue 7) usually stops it before NaN: either message.
        assert!(
            (msg.contains("diverged") || msg.contains("non-finite")) && msg.contains("step"),
            "{r}"
        );
        assert!(
            r["max_deflection"].is_null() && r["broken"].is_null(),
            "{r}"
        );
    }
}
