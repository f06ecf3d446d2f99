//! A study's rows come in the order of `--values`, whatever order they are given in (the runs
//! themselves go in parallel), and a sweep of any key with `--key` works the same way.

mod common;

use common::deforma_json as study;

#[test]
fn rows_follow_the_order_of_the_values() {
    let v = study(&["study", "ball-speed", "--values", "3000,250,1500", "--json"]);
    let rows = v["rows"].as_array().expect("rows");
    let values: Vec<f64> = rows.iter().map(|r| r["value"].as_f64().unwrap()).collect();
    assert_eq!(values, [3000.0, 250.0, 1500.0]);
    // 250 units/s is turned back, 1500 and 3000 pass (the default study brackets the pass
    // between 1000 and 1125 units/s).
    let outcomes: Vec<&str> = rows
        .iter()
        .map(|r| r["outcome"].as_str().unwrap())
        .collect();
    assert_eq!(outcomes, ["passed_through", "bounced", "passed_through"]);
}

#[test]
fn any_key_can_be_swept() {
    let v = study(&[
        "study",
        "--key",
        "contact.stiffness",
        "--values",
        "100,2000",
        "--duration",
        "1",
        "--json",
    ]);
    assert_eq!(v["study"], "contact.stiffness");
    assert_eq!(v["key"], "contact.stiffness");
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["value"], 100.0);
    // The swept key reaches the simulation: a 20 times stiffer contact changes the run.
    assert_ne!(rows[0]["max_deflection"], rows[1]["max_deflection"]);
}
