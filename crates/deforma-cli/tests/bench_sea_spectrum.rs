//! `deforma bench --sea` times the spectrum sea too (issue 19): one row per resolution, with
//! the choppy displacement and with heights only. Only shapes are checked here: speed is shown
//! by running the benchmark, never by a test on a shared machine.

mod common;

use common::deforma;

#[test]
fn bench_sea_has_a_spectrum_row_per_resolution() {
    let j = common::deforma_json(&[
        "bench",
        "--sea",
        "--resolutions",
        "16,30",
        "--waves",
        "1",
        "--steps",
        "2",
        "--samples",
        "1",
        "--json",
    ]);
    assert!(j["timed_spectrum"].as_str().unwrap().contains("ocean"));
    let rows = j["spectrum"].as_array().unwrap();
    let res: Vec<u64> = rows
        .iter()
        .map(|r| r["resolution"].as_u64().unwrap())
        .collect();
    assert_eq!(res, [16, 30]);
    for r in rows {
        for k in ["choppy_updates_per_s", "heights_updates_per_s"] {
            let v = r[k].as_f64().unwrap();
            assert!(v > 0.0 && v.is_finite(), "{k} = {v}");
        }
        let t = r["choppy_time_per_update_s"].as_f64().unwrap();
        let u = r["choppy_updates_per_s"].as_f64().unwrap();
        assert!((t * u - 1.0).abs() < 1e-9);
    }
}

#[test]
fn bench_sea_prints_the_spectrum_table() {
    let out = deforma(&[
        "bench",
        "--sea",
        "--resolutions",
        "16",
        "--waves",
        "1",
        "--steps",
        "2",
        "--samples",
        "1",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("SPECTRUM SEA: UPDATES PER SECOND"), "{text}");
    assert!(text.lines().any(|l| l.starts_with("16 x 16")), "{text}");
}
