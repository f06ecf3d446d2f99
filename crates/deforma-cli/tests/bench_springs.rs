//! `deforma bench` counts springs by SPEC.md's formulas (`deforma::net::spring_count`) for
//! every layout and grid it times, uses the report's 232 x 15 shape for 3480 particles (where
//! its structural 6713 and bend 6466 agree with the formula), and prints the report's two tables.
//! Only counts and shapes are checked here: speed is shown by running the benchmark, never by a
//! timed test.

mod common;

use common::deforma;
use deforma::net::spring_count;
use deforma::scene::Layout;

#[test]
fn bench_counts_springs_by_the_formulas() {
    let v = common::deforma_json(&[
        "bench",
        "--particles",
        "860,3480,9x5",
        "--steps",
        "1",
        "--samples",
        "1",
        "--json",
    ]);
    let cells = v["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 3 * 7, "every layout at every size");
    for c in cells {
        let layout = Layout::from_name(c["layout"].as_str().unwrap()).expect("a layout name");
        let (nx, ny) = (
            c["nx"].as_u64().unwrap() as usize,
            c["ny"].as_u64().unwrap() as usize,
        );
        assert_eq!(c["particles"].as_u64().unwrap() as usize, nx * ny);
        let want = spring_count(layout, nx, ny) as u64;
        assert_eq!(c["springs"].as_u64(), Some(want), "{c}");
        assert_eq!(c["springs_formula"].as_u64(), Some(want), "{c}");
        assert!(c["time_per_step_s"].as_f64().unwrap() > 0.0);
    }
    let at = |layout: &str, n: u64| {
        cells
            .iter()
            .find(|c| c["layout"] == layout && c["particles"] == n)
            .unwrap_or_else(|| panic!("{layout} at {n}"))
    };
    // The report's 3480 particles: 232 x 15, its structural and bend counts exactly.
    let s = at("structural", 3480);
    assert_eq!((s["nx"].as_u64(), s["ny"].as_u64()), (Some(232), Some(15)));
    assert_eq!(s["springs"], 6713);
    assert_eq!(s["report_springs"], 6713);
    assert_eq!(at("bend", 3480)["springs"], 6466);
    // 860 is not a multiple of 15: the most nearly square grid, 43 x 20.
    let s = at("shear", 860);
    assert_eq!((s["nx"].as_u64(), s["ny"].as_u64()), (Some(43), Some(20)));
    // An explicit shape is kept as given, with no report figures.
    let s = at("structural-shear-bend", 45);
    assert_eq!((s["nx"].as_u64(), s["ny"].as_u64()), (Some(9), Some(5)));
    assert!(s["report_springs"].is_null());
    for key in ["machine_threads", "threads", "profile", "timed"] {
        assert!(v.get(key).is_some(), "{key}");
    }
    // The timed step's precision (`sim.precision`, f64 unless --set).
    assert_eq!(v["precision"], "f64");
    assert_eq!(
        v["profile"],
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
}

#[test]
fn bench_prints_the_reports_two_tables() {
    let out = deforma(&[
        "bench",
        "--layouts",
        "structural,shear-bend",
        "--particles",
        "3480",
        "--steps",
        "1",
        "--samples",
        "1",
        "--threads",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for heading in [
        "TIME PER STEP (ms)",
        "NUMBER OF SPRINGS",
        "SPRING UPDATES PER SECOND",
    ] {
        assert!(text.contains(heading), "{heading}: {text}");
    }
    assert!(text.contains("3480 = 232 x 15"), "{text}");
    assert!(text.contains("1 threads"), "{text}");
    // The report's own figures stand beside ours: 6713 structural springs, 2.109 of time.
    assert!(
        text.contains("6713 [6713]") && text.contains("[2.109]"),
        "{text}"
    );
    assert!(
        text.contains("12934 [12940]"),
        "shear-bend: formula beside the report's count: {text}"
    );
}

#[test]
fn bench_bad_flags_exit_2() {
    for (args, says) in [
        (vec!["bench", "--layouts", "diagonal"], "diagonal"),
        (vec!["bench", "--particles", "1000,abc"], "abc"),
        (vec!["bench", "--particles", "3"], "from 4"),
        (vec!["bench", "--particles", "1x50"], "each side >= 2"),
        (vec!["bench", "--threads", "0"], "--threads 0"),
        (vec!["bench", "--steps", "0"], "--steps 0"),
    ] {
        let out = deforma(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn bench_sea_times_every_resolution_and_wave_count() {
    let j = common::deforma_json(&[
        "bench",
        "--sea",
        "--resolutions",
        "16,24",
        "--waves",
        "1,3",
        "--steps",
        "2",
        "--samples",
        "1",
        "--json",
    ]);
    let cells = j["cells"].as_array().unwrap();
    let got: Vec<(u64, u64)> = cells
        .iter()
        .map(|c| {
            (
                c["resolution"].as_u64().unwrap(),
                c["waves"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(got, [(16, 1), (16, 3), (24, 1), (24, 3)]);
    for c in cells {
        let t = c["time_per_update_s"].as_f64().unwrap();
        assert!(t > 0.0 && t.is_finite());
        let per = c["ns_per_node_wave"].as_f64().unwrap();
        let n = c["resolution"].as_f64().unwrap();
        let w = c["waves"].as_f64().unwrap();
        assert!((per - t * 1e9 / (n * n * w)).abs() <= 1e-9 * per);
    }
}

#[test]
fn bench_sea_bad_flags_exit_2() {
    for (args, says) in [
        (vec!["bench", "--sea", "--resolutions", "0"], "2..=4096"),
        (vec!["bench", "--sea", "--waves", "1,x"], "`x`"),
        (vec!["bench", "--sea", "--waves", "65"], "1..=64"),
        (vec!["bench", "--resolutions", "64"], "--sea"),
        (
            vec!["bench", "--sea", "--layouts", "shear"],
            "cannot be used",
        ),
        (vec!["bench", "--sea", "--set", "sea.kind=bogus"], "bogus"),
    ] {
        let out = deforma(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn bench_integrator_times_the_explicit_step_beside_it() {
    // Ratios and iteration counts are reported, not judged (no timed test): what is checked
    // is that they are there, consistent with the times beside them, and absent where they
    // have no meaning.
    let run = |integrator: &str| {
        let v = common::deforma_json(&[
            "bench",
            "--integrator",
            integrator,
            "--layouts",
            "structural",
            "--particles",
            "9x5",
            "--steps",
            "3",
            "--samples",
            "1",
            "--json",
        ]);
        assert_eq!(v["integrator"], integrator);
        v["cells"][0].clone()
    };
    let c = run("implicit-euler");
    let (t, e) = (
        c["time_per_step_s"].as_f64().unwrap(),
        c["explicit_time_per_step_s"].as_f64().unwrap(),
    );
    assert!(t > 0.0 && e > 0.0);
    assert!((c["time_over_explicit"].as_f64().unwrap() - t / e).abs() <= 1e-12 * t / e);
    let cg = c["cg_iterations_per_step"].as_f64().unwrap();
    assert!(cg >= 1.0, "a plucked net takes CG iterations: {cg}");
    // RK4 is compared too, but has no CG; symplectic Euler is the reference itself.
    let c = run("rk4");
    assert!(c["time_over_explicit"].as_f64().is_some());
    assert!(c.get("cg_iterations_per_step").is_none());
    let c = run("symplectic-euler");
    assert!(c.get("time_over_explicit").is_none() && c.get("explicit_time_per_step_s").is_none());
}

#[test]
fn bench_integrator_is_named_once_and_must_exist() {
    let out = deforma(&[
        "bench",
        "--integrator",
        "rk4",
        "--set",
        "sim.integrator=implicit-euler",
        "--particles",
        "9x5",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--integrator rk4") && err.contains("sim.integrator=implicit-euler"),
        "{err}"
    );
    let out = deforma(&["bench", "--integrator", "leapfrog", "--particles", "9x5"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("leapfrog") && err.contains("implicit-euler"),
        "{err}"
    );
}
