//! PNG plots of a study: one per measured column against the swept value, drawn with plotters
//! into an RGB buffer and encoded with the `png` crate. Text uses the DejaVu Sans font committed
//! under `assets/` (see `assets/DejaVuSans.LICENSE`), registered once for plotters' ab_glyph.

use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use deforma::study::{StudyResult, MEASURED};

/// DejaVu Sans, from Debian's fonts-dejavu-core (Bitstream Vera licence).
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

const W: u32 = 1000;
const H: u32 = 560;
const OUTCOMES: [&str; 5] = [
    "passed_through",
    "caught",
    "bounced",
    "not_reached",
    "error",
];

/// One plot file.
pub struct Plot {
    /// File name in the output directory.
    pub file: String,
    /// Its title.
    pub title: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

fn font() -> Result<(), String> {
    static INIT: Once = Once::new();
    let mut result = Ok(());
    INIT.call_once(|| {
        result = register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| "the committed font does not load".into());
    });
    result
}

fn outcome_color(o: &str) -> RGBColor {
    match o {
        "passed_through" => RGBColor(214, 39, 40),
        "bounced" => RGBColor(44, 160, 44),
        "caught" => RGBColor(31, 119, 180),
        "not_reached" => RGBColor(148, 103, 189),
        _ => RGBColor(120, 120, 120),
    }
}

/// Short names for categorical x labels (the seven layouts must fit side by side).
fn short(label: &str) -> String {
    label.replace("structural", "struct.")
}

/// The plots of a study, one per column of [`MEASURED`].
pub fn study_plots(r: &StudyResult) -> Result<Vec<Plot>, String> {
    font()?;
    let mut out = Vec::new();
    for &(col, title, unit) in MEASURED {
        let ys: Vec<Option<f64>> = r
            .rows
            .iter()
            .map(|row| match col {
                "outcome" => OUTCOMES
                    .iter()
                    .position(|o| *o == row.outcome)
                    .map(|p| p as f64),
                "max_deflection" => row.max_deflection,
                "max_contacts" => row.max_contacts.map(|c| c as f64),
                "broken" => row.broken.map(|c| c as f64),
                _ => row.rest_time,
            })
            .collect();
        let missing: Vec<String> = r
            .rows
            .iter()
            .zip(&ys)
            .filter(|(_, y)| y.is_none())
            .map(|(row, _)| {
                let why = if row.error.is_some() {
                    "run failed"
                } else {
                    "never at rest"
                };
                format!("{} ({why})", row.value.label())
            })
            .collect();
        let full_title = format!(
            "{title} vs {} — study {}, scene {}",
            r.axis, r.study, r.scene
        );
        let y_label = if unit.is_empty() {
            title.to_string()
        } else {
            format!("{title} ({unit})")
        };
        let png = draw(r, &full_title, &y_label, &ys, col == "outcome", &missing)
            .map_err(|e| format!("plot {col}: {e}"))?;
        out.push(Plot {
            file: format!("{col}.png"),
            title: format!("{title} vs {}", r.axis),
            png,
        });
    }
    Ok(out)
}

fn draw(
    r: &StudyResult,
    title: &str,
    y_label: &str,
    ys: &[Option<f64>],
    categorical_y: bool,
    missing: &[String],
) -> Result<Vec<u8>, String> {
    let numeric_x = r.rows.iter().all(|row| row.value.num().is_some());
    let xs: Vec<f64> = r
        .rows
        .iter()
        .enumerate()
        .map(|(i, row)| {
            if numeric_x {
                row.value.num().unwrap_or(0.0)
            } else {
                i as f64
            }
        })
        .collect();
    let labels: Vec<String> = r.rows.iter().map(|row| short(&row.value.label())).collect();
    let (x0, x1) = if numeric_x {
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
        (lo - pad, hi + pad)
    } else {
        (-0.5, xs.len() as f64 - 0.5)
    };
    let (y0, y1) = if categorical_y {
        (-0.5, OUTCOMES.len() as f64 - 0.5)
    } else {
        let vals: Vec<f64> = ys.iter().flatten().copied().collect();
        let hi = vals.iter().copied().fold(0.0, f64::max);
        let lo = vals.iter().copied().fold(0.0, f64::min);
        // Headroom above the highest point for the legend (upper right, up to five outcomes).
        let top = if hi > lo {
            hi + 0.3 * (hi - lo)
        } else {
            lo + 1.0
        };
        (lo, top)
    };
    let mut buf = vec![255u8; (W * H * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (W, H)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(if categorical_y { 120 } else { 80 })
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        let x_fmt = |x: &f64| {
            if numeric_x {
                let s = format!("{x:.3}");
                let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
                if s == "-0" {
                    "0".into()
                } else {
                    s
                }
            } else {
                let i = x.round();
                if (x - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < labels.len() {
                    labels[i as usize].clone()
                } else {
                    String::new()
                }
            }
        };
        let y_fmt = |y: &f64| {
            if categorical_y {
                let i = y.round();
                if (y - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < OUTCOMES.len() {
                    OUTCOMES[i as usize].to_string()
                } else {
                    String::new()
                }
            } else {
                let s = format!("{y:.3}");
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(r.axis.as_str())
            .y_desc(y_label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 16));
        if !numeric_x {
            mesh.x_labels(xs.len() * 2 + 1).disable_x_mesh();
        }
        if categorical_y {
            mesh.y_labels(OUTCOMES.len() * 2 + 1)
                .light_line_style(WHITE);
        }
        mesh.draw().map_err(|e| e.to_string())?;
        // A grey line through the points in value order (numeric x only), then the points
        // coloured by outcome.
        if numeric_x {
            let mut pts: Vec<(f64, f64)> = xs
                .iter()
                .zip(ys)
                .filter_map(|(&x, y)| y.map(|y| (x, y)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(LineSeries::new(
                    pts,
                    RGBColor(170, 170, 170).stroke_width(2),
                ))
                .map_err(|e| e.to_string())?;
        }
        for o in OUTCOMES {
            let pts: Vec<(f64, f64)> = xs
                .iter()
                .zip(ys)
                .zip(&r.rows)
                .filter(|(_, row)| row.outcome == o)
                .filter_map(|((&x, y), _)| y.map(|y| (x, y)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let c = outcome_color(o);
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 6, c.filled())))
                .map_err(|e| e.to_string())?
                .label(format!("ball {o}"))
                .legend(move |(x, y)| Circle::new((x, y), 5, c.filled()));
        }
        if !categorical_y {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .draw()
                .map_err(|e| e.to_string())?;
        }
        if !missing.is_empty() {
            root.draw_text(
                &format!("no value at: {}", missing.join(", ")),
                &("sans-serif", 14).into_font().color(&RGBColor(90, 90, 90)),
                (100, (H - 18) as i32),
            )
            .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    encode_png(&buf, W, H)
}

/// Encodes an RGB buffer as PNG.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(rgb).map_err(|e| e.to_string())?;
        wr.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}
