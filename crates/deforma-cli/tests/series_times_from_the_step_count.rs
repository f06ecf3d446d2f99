//! series.csv prints a goal frame's time from its step count, rounded to what dt resolves
//! ("0.567", never "0.5670000000000001"), and a sea frame's (taken at k / fps, between steps) to
//! a thousandth of a step.

mod common;

fn times(args: &[&str], name: &str) -> Vec<String> {
    let dir = common::temp_path(name);
    let out = common::command()
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect()
}

#[test]
fn series_times_come_from_the_step_count() {
    // The seed goal scene: dt = 1 ms, 60 frames/s, frame k at step round(k / 0.06).
    let t = times(&["goal", "--duration", "1"], "series-times-goal");
    assert_eq!(t.len(), 61);
    for (k, s) in t.iter().enumerate() {
        let step = (k as f64 / 0.06).round() as u64;
        let want = format!("{}", step as f64 / 1000.0);
        assert_eq!(s, &want, "frame {k}");
        let decimals = s.split('.').nth(1).map_or(0, str::len);
        assert!(decimals <= 3, "frame {k}: {s}");
    }
    assert_eq!(t[34], "0.567");

    // A sea at dt = 5 ms and 60 frames/s: k / 60 to a thousandth of a step (6 decimals).
    let t = times(&["calm-sea", "--duration", "0.5"], "series-times-sea");
    assert_eq!(t.len(), 31);
    for (k, s) in t.iter().enumerate() {
        let v: f64 = s.parse().unwrap();
        assert!((v - k as f64 / 60.0).abs() <= 5e-7, "frame {k}: {s}");
        let decimals = s.split('.').nth(1).map_or(0, str::len);
        assert!(decimals <= 6, "frame {k}: {s}");
    }
    assert_eq!(t[1], "0.016667");
    assert_eq!(t[3], "0.05");
}
