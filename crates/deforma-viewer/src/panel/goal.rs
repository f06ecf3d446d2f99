//! The goal scene's section of the panel: the net (self-collision included), the ball, the
//! contact springs, the wind.

use deforma::scene::{ContactMode, DampingMode, Layout, Pinned, Scene, WindConfig};
use three_d::egui;

use super::widgets::{combo, drag, slider, vec3_row, ON_RESET};

/// The goal scene's keys. Returns whether anything changed.
pub fn goal_keys(ui: &mut egui::Ui, s: &mut Scene) -> bool {
    let mut ch = false;
    let mut net = s.net_or_default();
    let mut ball = s.ball_or_default();
    let mut contact = s.contact_or_default();
    egui::CollapsingHeader::new("Net")
        .default_open(true)
        .show(ui, |ui| {
            ch |= combo(
                ui,
                "layout (1–7)",
                &mut net.layout,
                &Layout::ALL,
                Layout::name,
                true,
            );
            let mut pin = match &net.pinned {
                Pinned::None => 0,
                Pinned::Corners => 1,
                Pinned::Border => 2,
                Pinned::Top => 3,
                Pinned::Goal => 4,
                Pinned::List(_) => 5,
            };
            let names = ["none", "corners", "border", "top", "goal", "list"];
            let before = pin;
            egui::ComboBox::from_label(format!("pinned{ON_RESET}"))
                .selected_text(match &net.pinned {
                    Pinned::List(l) => format!("list of {}", l.len()),
                    _ => names[pin].to_string(),
                })
                .show_ui(ui, |ui| {
                    for (k, n) in names.iter().enumerate().take(5) {
                        ui.selectable_value(&mut pin, k, *n);
                    }
                });
            if pin != before {
                net.pinned = [
                    Pinned::None,
                    Pinned::Corners,
                    Pinned::Border,
                    Pinned::Top,
                    Pinned::Goal,
                ][pin]
                    .clone();
                ch = true;
            }
            ui.horizontal(|ui| {
                for c in net.nodes.iter_mut() {
                    ch |= ui.add(egui::DragValue::new(c).range(2..=400)).changed();
                }
                ui.label(format!("nodes [nx, ny]{ON_RESET}"));
            });
            ui.horizontal(|ui| {
                for c in net.spacing.iter_mut() {
                    ch |= drag(ui, c, 0.5);
                }
                ui.label(format!("spacing [x, y]{ON_RESET}"));
            });
            ch |= slider(
                ui,
                "stiffness",
                &mut net.stiffness,
                0.0..=5000.0,
                true,
                false,
            );
            ch |= slider(ui, "damping", &mut net.damping, 0.0..=200.0, true, false);
            ch |= combo(
                ui,
                "damping mode",
                &mut net.damping_mode,
                &[DampingMode::Relative, DampingMode::Axial],
                |m| match m {
                    DampingMode::Relative => "relative",
                    DampingMode::Axial => "axial",
                },
                false,
            );
            ch |= slider(
                ui,
                "node mass",
                &mut net.node_mass,
                0.001..=10.0,
                true,
                true,
            );
            let mut unbreakable = !net.break_force.is_finite();
            if ui.checkbox(&mut unbreakable, "unbreakable").changed() {
                net.break_force = if unbreakable { f64::INFINITY } else { 200.0 };
                ch = true;
            }
            if !unbreakable {
                ch |= slider(
                    ui,
                    "break force",
                    &mut net.break_force,
                    1.0..=10000.0,
                    true,
                    false,
                );
            }
            ch |= ui
                .checkbox(&mut net.self_collision, "self-collision")
                .changed();
            if net.self_collision {
                ch |= slider(
                    ui,
                    "thickness",
                    &mut net.thickness,
                    0.1..=100.0,
                    true,
                    false,
                );
            }
        });
    egui::CollapsingHeader::new("Ball")
        .default_open(true)
        .show(ui, |ui| {
            ch |= slider(ui, "radius", &mut ball.radius, 1.0..=300.0, true, false);
            let mut mass = ball.goal_mass();
            if slider(ui, "mass", &mut mass, 0.01..=100.0, true, false) {
                ball.mass = Some(mass);
                ch = true;
            }
            let v = ball.velocity;
            let mut speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if slider(ui, "speed", &mut speed, 0.0..=5000.0, false, true) {
                let old = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                ball.velocity = if old > 0.0 {
                    v.map(|c| c / old * speed)
                } else {
                    [0.0, 0.0, -speed]
                };
                ch = true;
            }
            ch |= vec3_row(ui, "velocity", &mut ball.velocity, 5.0, true);
            ch |= slider(ui, "distance", &mut ball.distance, 1.0..=2000.0, true, true);
            if ui
                .checkbox(&mut ball.fixed, format!("fixed{ON_RESET}"))
                .changed()
            {
                if ball.fixed {
                    ball.velocity = [0.0; 3];
                }
                ch = true;
            }
        });
    egui::CollapsingHeader::new("Contact")
        .default_open(false)
        .show(ui, |ui| {
            ch |= slider(
                ui,
                "stiffness",
                &mut contact.stiffness,
                0.0..=10000.0,
                true,
                false,
            );
            ch |= slider(
                ui,
                "activation distance",
                &mut contact.activation_distance,
                0.0..=300.0,
                false,
                false,
            );
            ch |= slider(
                ui,
                "rest length",
                &mut contact.rest_length,
                0.0..=300.0,
                false,
                false,
            );
            ch |= combo(
                ui,
                "mode",
                &mut contact.mode,
                &[ContactMode::Springs, ContactMode::Swept],
                |m| match m {
                    ContactMode::Springs => "springs",
                    ContactMode::Swept => "swept",
                },
                false,
            );
        });
    ch |= wind_keys(ui, &mut s.wind);
    if ch {
        s.net = Some(net);
        s.ball = Some(ball);
        s.contact = Some(contact);
    }
    ch
}

/// The `[wind]` keys (all live): a check box adds or removes the section.
fn wind_keys(ui: &mut egui::Ui, wind: &mut Option<WindConfig>) -> bool {
    let mut ch = false;
    egui::CollapsingHeader::new("Wind")
        .default_open(wind.is_some())
        .show(ui, |ui| {
            let mut on = wind.is_some();
            if ui.checkbox(&mut on, "wind").changed() {
                *wind = on.then(WindConfig::default);
                ch = true;
            }
            if let Some(w) = wind {
                ch |= vec3_row(ui, "velocity", &mut w.velocity, 5.0, false);
                ch |= slider(ui, "drag", &mut w.drag, 0.0..=3.0, false, false);
                ch |= slider(ui, "lift", &mut w.lift, 0.0..=3.0, false, false);
                ch |= slider(
                    ui,
                    "air density",
                    &mut w.air_density,
                    1e-8..=1e-4,
                    true,
                    false,
                );
                ch |= slider(
                    ui,
                    "gust amplitude",
                    &mut w.gust_amplitude,
                    0.0..=2.0,
                    false,
                    false,
                );
                ch |= slider(
                    ui,
                    "gust period",
                    &mut w.gust_period,
                    0.05..=20.0,
                    true,
                    false,
                );
            }
        });
    ch
}
