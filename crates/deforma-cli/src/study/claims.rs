//! The report's claims (SPEC.md, "What the report observed", items 1–10) checked against a
//! study's rows. Every verdict is computed from the rows; nothing here is written per study by
//! hand except the report's own words.

use deforma::scene::Layout;

use deforma::study::{fmt_num, Row, StudyResult, Value};

/// The verdicts: one line per report item, one line per row.
pub struct Claims {
    /// Items 1–10, each with what the report said and whether this run shows it.
    pub items: Vec<String>,
    /// One line per row: what the report predicts for it and whether the row agrees.
    pub rows: Vec<String>,
}

const ITEMS: [(&str, &str); 10] = [
    ("More springs resist more: combined layouts deflect less than the basic ones.", "layout"),
    (
        "Structural and bend nets tear straight across, shear nets tear obliquely.",
        "none: the tear pattern is a picture, seen in the frames of `deforma run --out`",
    ),
    ("A fast enough ball passes through the net (the contact springs cannot reverse it).", "ball-speed"),
    (
        "A heavier ball deforms the net more; a bend net under a heavy ball (mass 10) can open wide enough to pass.",
        "ball-mass",
    ),
    (
        "A ball of radius below half the particle spacing, aimed between particles, passes without touching any; \
         a larger ball touches more particles.",
        "ball-radius",
    ),
    ("Heavier particles accelerate less and the net stretches less.", "node-mass"),
    (
        "Fewer nodes over the same net size: fewer contacts, and the ball can pass; more nodes: more contacts, \
         a more realistic catch.",
        "nodes",
    ),
    ("Higher stiffness gives smaller elongations.", "stiffness"),
    (
        "With kd = 0 the net never comes to rest; higher kd brings it to rest sooner; very high kd misbehaves \
         with explicit integration.",
        "damping",
    ),
    (
        "Cost grows with the number of springs (the report's time and spring tables).",
        "none: `deforma bench` measures it",
    ),
];

/// Which report item a swept key addresses.
fn item_of(r: &StudyResult) -> Option<usize> {
    let numeric = r.rows.iter().all(|x| x.value.num().is_some());
    match r.key.as_str() {
        "net.layout" => Some(1),
        "ball.velocity" if numeric => Some(3),
        "ball.mass" if numeric => Some(4),
        "ball.radius" if numeric => Some(5),
        "net.node_mass" if numeric => Some(6),
        "net.nodes" if numeric => Some(7),
        "net.stiffness" if numeric => Some(8),
        "net.damping" if numeric => Some(9),
        _ => None,
    }
}

fn ok(b: bool) -> &'static str {
    if b {
        "consistent"
    } else {
        "NOT consistent"
    }
}

fn verdict(b: bool) -> &'static str {
    if b {
        "**shown**"
    } else {
        "**not shown**"
    }
}

/// Indices of the rows that ran, sorted by their numeric value.
fn sorted_ok(r: &StudyResult) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..r.rows.len())
        .filter(|&i| r.rows[i].error.is_none() && r.rows[i].value.num().is_some())
        .collect();
    idx.sort_by(|&a, &b| {
        let (x, y) = (
            r.rows[a].value.num().unwrap_or(0.0),
            r.rows[b].value.num().unwrap_or(0.0),
        );
        x.total_cmp(&y)
    });
    idx
}

fn lbl(row: &Row) -> String {
    row.value.label()
}

/// A monotone trend of `metric` over the sorted rows: `rising` or falling (ties allowed).
/// Returns whether it holds over every neighbouring pair (and the ends differ), and a line per row.
fn trend(
    r: &StudyResult,
    what: &str,
    metric: impl Fn(&Row) -> Option<f64>,
    rising: bool,
    rows: &mut [Option<String>],
) -> (bool, String) {
    let idx = sorted_ok(r);
    let word = if rising { "rise" } else { "fall" };
    let mut all = true;
    let mut prev: Option<(usize, f64)> = None;
    let (mut first, mut last) = (None, None);
    for &i in &idx {
        let Some(m) = metric(&r.rows[i]) else {
            continue;
        };
        first.get_or_insert(m);
        last = Some(m);
        rows[i] = Some(match prev {
            None => format!(
                "{}: {what} {} (the first row: the reference)",
                lbl(&r.rows[i]),
                num(m)
            ),
            Some((p, pm)) => {
                let good = if rising { m >= pm } else { m <= pm };
                all &= good;
                format!(
                    "{}: {what} {}, from {} at {}; the report expects it to {word} or stay level: {}",
                    lbl(&r.rows[i]),
                    num(m),
                    num(pm),
                    lbl(&r.rows[p]),
                    ok(good)
                )
            }
        });
        prev = Some((i, m));
    }
    let (Some(a), Some(b)) = (first, last) else {
        return (false, "no rows ran".into());
    };
    let ends = if rising { b > a } else { b < a };
    let shown = all && ends && idx.len() >= 2;
    let (ing, not) = if rising {
        ("rising", "not rising")
    } else {
        ("falling", "not falling")
    };
    (
        shown,
        format!(
            "{what} goes from {} to {} over the values, {} at every step",
            num(a),
            num(b),
            if all { ing } else { not },
        ),
    )
}

/// A trend's text with its verdict.
fn trended((shown, text): (bool, String)) -> String {
    format!("{text}: {}", verdict(shown))
}

/// A figure for the text: integers as integers, others with 3 decimals.
fn num(x: f64) -> String {
    if x == x.trunc() {
        fmt_num(x)
    } else {
        format!("{x:.3}")
    }
}

/// Checks the claims against the rows.
pub fn check(r: &StudyResult) -> Claims {
    let item = item_of(r);
    let mut rows: Vec<Option<String>> = vec![None; r.rows.len()];
    let measured = match item {
        Some(1) => layouts(r, &mut rows),
        Some(3) => speed(r, &mut rows),
        Some(4) => {
            // The deformation claim is about a ball the net holds: a ball that passes leaves.
            let held = |x: &Row| {
                if x.outcome == "passed_through" {
                    None
                } else {
                    x.max_deflection
                }
            };
            let mut s = trended(trend(
                r,
                "max deflection (ball held or turned back)",
                held,
                true,
                &mut rows,
            ));
            let bend_heavy: Vec<&Row> = r
                .rows
                .iter()
                .filter(|x| {
                    x.facts.layout == Some(Layout::Bend) && x.value.num().is_some_and(|m| m >= 10.0)
                })
                .collect();
            if bend_heavy.is_empty() {
                s.push_str(
                    ". The bend case (mass 10) is not in this run: add --set net.layout=bend \
                     and values >= 10",
                );
            } else {
                let passed: Vec<String> = bend_heavy
                    .iter()
                    .filter(|x| x.outcome == "passed_through")
                    .map(|x| lbl(x))
                    .collect();
                s.push_str(&format!(
                    ". Bend net, mass >= 10: the ball passes at {}: {}",
                    if passed.is_empty() {
                        "none of them".into()
                    } else {
                        passed.join(", ")
                    },
                    verdict(!passed.is_empty())
                ));
            }
            s
        }
        Some(5) => radius(r, &mut rows),
        Some(6) => trended(trend(
            r,
            "max deflection",
            |x| x.max_deflection,
            false,
            &mut rows,
        )),
        Some(7) => nodes(r, &mut rows),
        Some(8) => trended(trend(
            r,
            "max deflection",
            |x| x.max_deflection,
            false,
            &mut rows,
        )),
        Some(9) => damping(r, &mut rows),
        _ => String::new(),
    };
    let mut items = Vec::new();
    for (k, (said, study)) in ITEMS.iter().enumerate() {
        let n = k + 1;
        let line = if item == Some(n) {
            format!("{n}. **Report:** {said} **This run:** {measured}.")
        } else if let Some(how) = study.strip_prefix("none: ") {
            format!("{n}. **Report:** {said} Not measured by a study ({how}).")
        } else {
            format!("{n}. **Report:** {said} Not measured by this study (`deforma study {study}`).")
        };
        items.push(line);
    }
    let rows = r
        .rows
        .iter()
        .zip(rows)
        .map(|(row, line)| match (&row.error, line) {
            (Some(e), _) => format!("{}: the run failed ({e})", lbl(row)),
            (None, Some(l)) => l,
            (None, None) if item.is_none() => {
                format!(
                    "{}: {}; the report makes no claim about {}",
                    lbl(row),
                    row.outcome,
                    r.key
                )
            }
            (None, None) => format!("{}: {} (not part of the check)", lbl(row), row.outcome),
        })
        .collect();
    Claims { items, rows }
}

fn layouts(r: &StudyResult, rows: &mut [Option<String>]) -> String {
    let find = |l: Layout| {
        r.rows.iter().find(|x| {
            x.error.is_none()
                && matches!(&x.value, Value::Text(t) if Layout::from_name(t) == Some(l))
        })
    };
    let parts = |l: Layout| {
        let mut p = Vec::new();
        if l.has_structural() {
            p.push(Layout::Structural);
        }
        if l.has_shear() {
            p.push(Layout::Shear);
        }
        if l.has_bend() {
            p.push(Layout::Bend);
        }
        p
    };
    let (mut checked, mut all) = (0, true);
    for (i, row) in r.rows.iter().enumerate() {
        let Value::Text(t) = &row.value else { continue };
        let Some(l) = Layout::from_name(t) else {
            continue;
        };
        let Some(d) = row.max_deflection else {
            continue;
        };
        let ps = parts(l);
        if ps.len() == 1 {
            rows[i] = Some(format!(
                "{t}: a basic layout, max deflection {d:.2} (the reference for the combined layouts that contain it)"
            ));
            continue;
        }
        let mut cmp = Vec::new();
        let mut good = true;
        for p in ps {
            match find(p).and_then(|x| x.max_deflection) {
                Some(pd) => {
                    good &= d < pd;
                    cmp.push(format!("{} {pd:.2}", p.name()));
                }
                None => cmp.push(format!("{} not in this run", p.name())),
            }
        }
        checked += 1;
        all &= good;
        rows[i] = Some(format!(
            "{t}: max deflection {d:.2}, against its parts {}; the report expects less than each part: {}",
            cmp.join(", "),
            ok(good)
        ));
    }
    format!(
        "{checked} combined layouts compared with their parts, {} deflects less than each of its parts: {}",
        if all { "each" } else { "not each" },
        verdict(all && checked > 0)
    )
}

fn speed(r: &StudyResult, rows: &mut [Option<String>]) -> String {
    let idx = sorted_ok(r);
    let passes = |i: usize| r.rows[i].outcome == "passed_through";
    let held: Vec<usize> = idx.iter().copied().filter(|&i| !passes(i)).collect();
    let pass: Vec<usize> = idx.iter().copied().filter(|&i| passes(i)).collect();
    let v = |i: usize| r.rows[i].value.num().unwrap_or(0.0);
    let fastest_held = held.iter().map(|&i| v(i)).fold(f64::NEG_INFINITY, f64::max);
    let slowest_pass = pass.iter().map(|&i| v(i)).fold(f64::INFINITY, f64::min);
    let shown = !held.is_empty() && !pass.is_empty() && fastest_held < slowest_pass;
    for &i in &idx {
        let row = &r.rows[i];
        rows[i] = Some(if shown {
            let expect_pass = v(i) >= slowest_pass;
            format!(
                "{}: {} ({} contacts at most); the ball passes from somewhere in {} .. {} on, so the report \
                 expects {} here: {}",
                lbl(row),
                row.outcome,
                row.max_contacts.unwrap_or(0),
                fmt_num(fastest_held),
                fmt_num(slowest_pass),
                if expect_pass { "a pass" } else { "the ball turned back or held" },
                ok(expect_pass == passes(i))
            )
        } else {
            format!(
                "{}: {}; no single pass-through speed separates these rows",
                lbl(row),
                row.outcome
            )
        });
    }
    if shown {
        format!(
            "the ball is turned back or held up to {} units/s and passes from {} units/s on (every faster \
             row passes): {}",
            fmt_num(fastest_held),
            fmt_num(slowest_pass),
            verdict(true)
        )
    } else if pass.is_empty() {
        format!(
            "no row passes through: {} (try faster speeds)",
            verdict(false)
        )
    } else {
        format!(
            "passing and held rows are mixed, or none is held: {}",
            verdict(false)
        )
    }
}

fn radius(r: &StudyResult, rows: &mut [Option<String>]) -> String {
    let idx = sorted_ok(r);
    let mut all = true;
    let (mut small, mut big) = (0, 0);
    for &i in &idx {
        let row = &r.rows[i];
        let f = &row.facts;
        let contacts = row.max_contacts.unwrap_or(0);
        let untouched = f.activation < f.nearest_node;
        let good = if untouched {
            small += 1;
            contacts == 0 && row.outcome == "passed_through"
        } else {
            big += 1;
            contacts > 0
        };
        all &= good;
        rows[i] = Some(format!(
            "{}: contact reach {:.1} {} the nearest node's distance {:.2} from the ball's path, so the report \
             expects {}; {} with {contacts} contacts at most: {}",
            lbl(row),
            f.activation,
            if untouched { "<" } else { ">=" },
            f.nearest_node,
            if untouched { "a pass without touching" } else { "contacts" },
            row.outcome,
            ok(good)
        ));
    }
    let (more, _) = {
        let mut tmp = vec![None; r.rows.len()];
        trend(
            r,
            "max contacts",
            |x| x.max_contacts.map(|c| c as f64),
            true,
            &mut tmp,
        )
    };
    let nearest = idx
        .first()
        .map(|&i| r.rows[i].facts.nearest_node)
        .unwrap_or(f64::NAN);
    let shown = all && small > 0 && big > 0 && more;
    format!(
        "the report's rule is r < spacing / 2; exactly, a contact spring forms when a node comes within the \
         activation distance (r + 1 here) of the ball's centre, and the nearest node is {nearest:.2} from the \
         ball's path. {small} rows below that reach, {big} above; every row {} its prediction, and the most \
         contacts {} with the radius: {}",
        if all { "matches" } else { "does not match" },
        if more { "grow" } else { "do not grow" },
        verdict(shown)
    )
}

fn nodes(r: &StudyResult, rows: &mut [Option<String>]) -> String {
    let (more, s) = trend(
        r,
        "max contacts",
        |x| x.max_contacts.map(|c| c as f64),
        true,
        rows,
    );
    let idx = sorted_ok(r);
    let passed: Vec<String> = idx
        .iter()
        .filter(|&&i| r.rows[i].outcome == "passed_through")
        .map(|&i| lbl(&r.rows[i]))
        .collect();
    let last_held = idx
        .last()
        .is_some_and(|&i| r.rows[i].outcome != "passed_through");
    let first_pass = idx
        .first()
        .is_some_and(|&i| r.rows[i].outcome == "passed_through");
    for &i in &idx {
        if let Some(l) = rows[i].as_mut() {
            l.push_str(&format!(" (ball: {})", r.rows[i].outcome));
        }
    }
    format!(
        "{s}; the ball passes at {} nodes per side, {} at the fewest nodes and {} at the most: {}",
        if passed.is_empty() {
            "none of these".into()
        } else {
            passed.join(", ")
        },
        if first_pass { "passing" } else { "not passing" },
        if last_held {
            "held or turned back"
        } else {
            "passing"
        },
        verdict(more && first_pass && last_held)
    )
}

fn damping(r: &StudyResult, rows: &mut [Option<String>]) -> String {
    let idx = sorted_ok(r);
    let kd = |i: usize| r.rows[i].value.num().unwrap_or(0.0);
    // (a) kd = 0 never rests.
    let zero: Vec<usize> = idx.iter().copied().filter(|&i| kd(i) == 0.0).collect();
    let a = zero.iter().all(|&i| r.rows[i].rest_time.is_none());
    for &i in &zero {
        rows[i] = Some(format!(
            "{}: rest time {}; the report expects the net never to rest with kd = 0: {}",
            lbl(&r.rows[i]),
            r.rows[i]
                .rest_time
                .map(|t| format!("{t:.3} s"))
                .unwrap_or("never".into()),
            ok(r.rows[i].rest_time.is_none())
        ));
    }
    // (b) rest times fall as kd rises, over the runs that did not fail.
    let pos: Vec<usize> = idx.iter().copied().filter(|&i| kd(i) > 0.0).collect();
    let rt = |i: usize| r.rows[i].rest_time.unwrap_or(f64::INFINITY);
    let mut b = pos.len() >= 2;
    for w in pos.windows(2) {
        let good = rt(w[1]) < rt(w[0]);
        b &= good;
        rows[w[1]] = Some(format!(
            "{}: rest time {}, from {} at kd {}; the report expects it sooner: {}",
            lbl(&r.rows[w[1]]),
            r.rows[w[1]]
                .rest_time
                .map(|t| format!("{t:.3} s"))
                .unwrap_or("never".into()),
            r.rows[w[0]]
                .rest_time
                .map(|t| format!("{t:.3} s"))
                .unwrap_or("never".into()),
            lbl(&r.rows[w[0]]),
            ok(good)
        ));
    }
    if let Some(&i) = pos.first() {
        rows[i].get_or_insert(format!(
            "{}: rest time {} (the lightest damping > 0: the reference)",
            lbl(&r.rows[i]),
            r.rows[i]
                .rest_time
                .map(|t| format!("{t:.3} s"))
                .unwrap_or("never".into())
        ));
    }
    // (c) very high kd misbehaves: runs that failed above every run that did not.
    let failed: Vec<&Row> = r.rows.iter().filter(|x| x.error.is_some()).collect();
    let top_ok = idx.iter().map(|&i| kd(i)).fold(f64::NEG_INFINITY, f64::max);
    let c = !failed.is_empty()
        && failed
            .iter()
            .all(|x| x.value.num().is_some_and(|v| v > top_ok));
    let integrators: Vec<&str> = failed
        .iter()
        .filter_map(|x| x.facts.integrator.map(|i| i.name()))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let c_text = if failed.is_empty() {
        "no run failed, so very high kd is not reached by these values".to_string()
    } else {
        format!(
            "the runs at kd {} failed ({}), {} every run that did not",
            failed.iter().map(|x| lbl(x)).collect::<Vec<_>>().join(", "),
            integrators.join(", "),
            if c { "above" } else { "not all above" }
        )
    };
    format!(
        "kd = 0 {}; rest times {} as kd rises over {} runs with kd > 0; {c_text}: {}",
        if zero.is_empty() {
            "is not in this run".to_string()
        } else if a {
            "never rests".to_string()
        } else {
            "comes to rest".to_string()
        },
        if b { "fall" } else { "do not all fall" },
        pos.len(),
        verdict(a && !zero.is_empty() && b && c)
    )
}
