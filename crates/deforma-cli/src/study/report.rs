//! A study's text: the table printed, `study.csv` and `report.md` (with the claims).

use std::fmt::Write as _;

use super::claims;
use deforma::study::{Row, StudyResult, Value};

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

pub fn csv(r: &StudyResult) -> String {
    let q = |t: &str| {
        if t.contains([',', '"', '\n']) {
            format!("\"{}\"", t.replace('"', "\"\""))
        } else {
            t.to_string()
        }
    };
    // One value column, or one per key of a study over several keys (named by the key).
    let head = if r.keys.is_empty() {
        "value".to_string()
    } else {
        r.keys.iter().map(|k| q(k)).collect::<Vec<_>>().join(",")
    };
    let mut s = format!("{head},outcome,max_deflection,max_contacts,broken,rest_time,error\n");
    for row in &r.rows {
        let value = match &row.value {
            Value::Point(vs) => vs
                .iter()
                .map(|v| q(&v.label()))
                .collect::<Vec<_>>()
                .join(","),
            v => q(&v.label()),
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            value,
            row.outcome,
            opt(row.max_deflection),
            opt(row.max_contacts),
            opt(row.broken),
            opt(row.rest_time),
            q(row.error.as_deref().unwrap_or(""))
        );
    }
    s
}

fn rest_text(row: &Row) -> String {
    match (row.rest_time, &row.error) {
        (_, Some(_)) => "-".into(),
        (Some(t), None) => format!("{t:.3}"),
        (None, None) => "never".into(),
    }
}

fn header(r: &StudyResult) -> String {
    let sets = if r.sets.is_empty() {
        String::new()
    } else {
        format!(", --set {}", r.sets.join(" --set "))
    };
    format!(
        "study {}: scene {}, sweeping {} ({}), {} s per run{sets}",
        r.study, r.scene, r.key, r.axis, r.duration
    )
}

pub fn table_text(r: &StudyResult, wall: f64) -> String {
    let mut s = header(r);
    let _ = writeln!(
        s,
        "; {} runs on {} threads in {wall:.1} s",
        r.rows.len(),
        rayon::current_num_threads()
    );
    let w = r
        .rows
        .iter()
        .map(|x| x.value.label().len())
        .max()
        .unwrap_or(5)
        .max(5);
    let _ = writeln!(
        s,
        "{:<w$}  {:<14}  {:>14}  {:>12}  {:>6}  {:>13}",
        "value", "outcome", "max deflection", "max contacts", "broken", "rest time (s)"
    );
    for row in &r.rows {
        let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "-".into());
        let u = |x: Option<usize>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            s,
            "{:<w$}  {:<14}  {:>14}  {:>12}  {:>6}  {:>13}",
            row.value.label(),
            row.outcome,
            f(row.max_deflection),
            u(row.max_contacts),
            u(row.broken),
            rest_text(row)
        );
        if let Some(e) = &row.error {
            let _ = writeln!(s, "{:<w$}    error: {e}", "");
        }
    }
    s
}

pub fn report_md(r: &StudyResult, plots: &[(String, String)]) -> String {
    let mut s = format!("# Study `{}`\n\n{}.\n\n", r.study, header(r));
    s.push_str(
        "| value | outcome | max deflection (units) | max contacts | broken | rest time (s) |\n",
    );
    s.push_str("|---|---|---:|---:|---:|---:|\n");
    for row in &r.rows {
        let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into());
        let u = |x: Option<usize>| x.map(|v| v.to_string()).unwrap_or_else(|| "–".into());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            row.value.label(),
            row.outcome,
            f(row.max_deflection),
            u(row.max_contacts),
            u(row.broken),
            rest_text(row)
        );
    }
    for row in r.rows.iter().filter(|x| x.error.is_some()) {
        let _ = writeln!(
            s,
            "\nError at {}: {}",
            row.value.label(),
            row.error.as_deref().unwrap_or("")
        );
    }
    s.push_str("\n## Plots\n\n");
    for (file, title) in plots {
        let _ = writeln!(s, "![{title}]({file})\n");
    }
    let c = claims::check(r);
    s.push_str("## What the report observed (SPEC.md items 1–10), and what this run shows\n\n");
    for line in &c.items {
        let _ = writeln!(s, "{line}");
    }
    s.push_str("\n## Row by row\n\n");
    for line in &c.rows {
        let _ = writeln!(s, "- {line}");
    }
    s
}
