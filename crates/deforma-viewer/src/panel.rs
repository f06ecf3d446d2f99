//! The side panel: every key of the running scene as a slider, drop-down or field, the run
//! controls, the live figures and plots, and loading and saving scenes.

use std::ops::RangeInclusive;

use deforma::scene::{
    ContactMode, DampingMode, Integrator, Layout, Pinned, Scene, SceneKind, Substeps,
};
use three_d::egui::{self, Color32, RichText, SliderClamping};

use crate::sim::Figures;

/// Marks a key that takes effect on reset.
pub const ON_RESET: &str = " ↻";

/// What the user asked for this frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Actions {
    /// Rebuild the simulation from the edited scene.
    pub reset: bool,
    /// Take one step (while paused).
    pub step: bool,
    /// Toggle pause.
    pub toggle_pause: bool,
    /// Send the ball back to its start.
    pub shoot_again: bool,
    /// Put the camera back.
    pub reset_camera: bool,
    /// Load this built-in scene.
    pub load_builtin: Option<String>,
    /// Load the scene file at the load path (native only).
    pub load_file: bool,
    /// Save the edited scene to the save path (native only).
    pub save_file: bool,
}

/// The panel's own state (text fields, messages).
#[derive(Debug, Clone, Default)]
pub struct PanelState {
    /// The scene file path to load from.
    pub load_path: String,
    /// The scene file path to save to.
    pub save_path: String,
    /// The last message (load / save / validation), and whether it is an error.
    pub message: Option<(String, bool)>,
    /// Whether edits wait for a reset.
    pub pending: bool,
    /// Whether the simulation is paused.
    pub paused: bool,
    /// Slow-motion factor, simulated seconds per wall second.
    pub speed: f64,
    /// Whether file paths can be used (native).
    pub files: bool,
    /// The edited scene's TOML, shown on request.
    pub show_toml: bool,
}

fn slider(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut f64,
    range: RangeInclusive<f64>,
    log: bool,
    on_reset: bool,
) -> bool {
    let text = if on_reset {
        format!("{label}{ON_RESET}")
    } else {
        label.to_string()
    };
    ui.add(
        egui::Slider::new(v, range)
            .logarithmic(log)
            .clamping(SliderClamping::Never)
            .text(text),
    )
    .changed()
}

fn drag(ui: &mut egui::Ui, v: &mut f64, speed: f64) -> bool {
    ui.add(egui::DragValue::new(v).speed(speed)).changed()
}

fn vec3_row(ui: &mut egui::Ui, label: &str, v: &mut [f64; 3], speed: f64, on_reset: bool) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        for c in v.iter_mut() {
            changed |= drag(ui, c, speed);
        }
        ui.label(if on_reset {
            format!("{label}{ON_RESET}")
        } else {
            label.to_string()
        });
    });
    changed
}

fn combo<T: Copy + PartialEq>(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut T,
    all: &[T],
    name: impl Fn(T) -> &'static str,
    on_reset: bool,
) -> bool {
    let before = *v;
    let text = if on_reset {
        format!("{label}{ON_RESET}")
    } else {
        label.to_string()
    };
    egui::ComboBox::from_label(text)
        .selected_text(name(*v))
        .show_ui(ui, |ui| {
            for &o in all {
                ui.selectable_value(v, o, name(o));
            }
        });
    *v != before
}

/// The run controls: pause, step, reset, shoot again, slow motion, camera.
pub fn controls(ui: &mut egui::Ui, st: &mut PanelState, kind: SceneKind, a: &mut Actions) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .button(if st.paused { "▶ Play" } else { "⏸ Pause" })
            .on_hover_text("space")
            .clicked()
        {
            a.toggle_pause = true;
        }
        if ui.button("Step").on_hover_text("s").clicked() {
            a.step = true;
        }
        let reset = if st.pending {
            RichText::new("Reset ↻").color(Color32::YELLOW)
        } else {
            RichText::new("Reset")
        };
        if ui
            .button(reset)
            .on_hover_text("r: rebuild from the panel's values")
            .clicked()
        {
            a.reset = true;
        }
        if kind == SceneKind::Goal
            && ui
                .button("Shoot again")
                .on_hover_text("the ball back to its start, the net as it is")
                .clicked()
        {
            a.shoot_again = true;
        }
        if ui
            .button("Camera")
            .on_hover_text("c: reset the camera")
            .clicked()
        {
            a.reset_camera = true;
        }
    });
    ui.add(
        egui::Slider::new(&mut st.speed, 0.01..=2.0)
            .logarithmic(true)
            .text("speed (× real time)"),
    );
    if st.pending {
        ui.colored_label(
            Color32::YELLOW,
            format!("Changes marked{ON_RESET} apply on reset (r)."),
        );
    }
}

/// The scene section: built-in scenes, load and save.
pub fn scene_io(
    ui: &mut egui::Ui,
    st: &mut PanelState,
    edit: &Scene,
    current: &str,
    a: &mut Actions,
) {
    egui::ComboBox::from_label("built-in scene")
        .selected_text(current)
        .show_ui(ui, |ui| {
            for name in Scene::builtin_names() {
                if ui.selectable_label(name == current, name).clicked() {
                    a.load_builtin = Some(name.to_string());
                }
            }
        });
    if st.files {
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut st.load_path)
                    .desired_width(180.0)
                    .hint_text("scene.toml"),
            );
            if ui.button("Load").clicked() {
                a.load_file = true;
            }
        });
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut st.save_path)
                    .desired_width(180.0)
                    .hint_text("my-scene.toml"),
            );
            if ui
                .button("Save")
                .on_hover_text("the panel's values, as a scene `deforma run` accepts")
                .clicked()
            {
                a.save_file = true;
            }
        });
    }
    ui.checkbox(&mut st.show_toml, "show the scene's TOML");
    if st.show_toml {
        let mut text = edit.to_toml_string();
        egui::ScrollArea::vertical()
            .id_salt("toml")
            .max_height(220.0)
            .show(ui, |ui| {
                ui.add(
                    egui::TextEdit::multiline(&mut text)
                        .code_editor()
                        .desired_width(f32::INFINITY),
                );
            });
    }
    if let Some((m, err)) = &st.message {
        ui.colored_label(
            if *err {
                Color32::from_rgb(255, 110, 100)
            } else {
                Color32::LIGHT_GREEN
            },
            m,
        );
    }
}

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
    if ch {
        s.net = Some(net);
        s.ball = Some(ball);
        s.contact = Some(contact);
    }
    ch
}

/// The `[sim]` keys and gravity. Returns whether anything changed.
pub fn sim_keys(ui: &mut egui::Ui, s: &mut Scene) -> bool {
    let mut ch = false;
    egui::CollapsingHeader::new("Time stepping")
        .default_open(true)
        .show(ui, |ui| {
            ch |= slider(ui, "dt (s)", &mut s.sim.dt, 1e-5..=0.02, true, false);
            ch |= combo(
                ui,
                "integrator",
                &mut s.sim.integrator,
                &Integrator::ALL,
                Integrator::name,
                false,
            );
            let mut auto = s.sim.substeps == Substeps::Auto;
            ui.horizontal(|ui| {
                if let Substeps::Fixed(n) = &mut s.sim.substeps {
                    ch |= ui.add(egui::DragValue::new(n).range(1..=1000)).changed();
                }
                ui.label("substeps");
                if ui.checkbox(&mut auto, "auto").changed() {
                    s.sim.substeps = if auto {
                        Substeps::Auto
                    } else {
                        Substeps::Fixed(1)
                    };
                    ch = true;
                }
            });
            ch |= vec3_row(ui, "gravity", &mut s.gravity, 1.0, false);
        });
    ch
}

/// The live figures and plots.
pub fn figures(ui: &mut egui::Ui, f: &Figures, kind: SceneKind) {
    egui::Grid::new("figures").num_columns(2).show(ui, |ui| {
        let mut row = |k: &str, v: String| {
            ui.label(k);
            ui.monospace(v);
            ui.end_row();
        };
        row("time", format!("{:.3} s  ({} steps)", f.time, f.steps));
        row("fps", format!("{:.0}", f.fps));
        row(
            "step",
            format!("{:.3} ms × {}/frame", f.step_ms, f.steps_last_frame),
        );
        row("speed", format!("{:.2} × real time", f.realtime));
        if kind == SceneKind::Goal {
            row(
                "springs",
                format!("{} live, {} broken", f.springs_live, f.springs_broken),
            );
            row("contacts", format!("{}", f.contacts));
        }
        row("kinetic energy", format!("{:.4e}", f.kinetic));
    });
    plot(
        ui,
        "kinetic energy",
        &f.kinetic_history,
        Color32::from_rgb(255, 190, 60),
    );
    if kind == SceneKind::Goal {
        plot(
            ui,
            "contacts",
            &f.contact_history,
            Color32::from_rgb(110, 200, 255),
        );
    }
    if let Some(e) = &f.error {
        ui.colored_label(Color32::from_rgb(255, 110, 100), format!("stopped: {e}"));
    }
}

/// A small line plot of (t, v) samples, scaled to its own range.
pub fn plot(ui: &mut egui::Ui, label: &str, data: &[(f64, f64)], colour: Color32) {
    let (rect, _) =
        ui.allocate_exact_size(egui::vec2(ui.available_width(), 60.0), egui::Sense::hover());
    let p = ui.painter_at(rect);
    p.rect_filled(rect, 2.0, Color32::from_gray(18));
    if data.len() >= 2 {
        let (t0, t1) = (data[0].0, data[data.len() - 1].0);
        let vmax = data.iter().map(|d| d.1).fold(0.0f64, f64::max);
        let vmin = data
            .iter()
            .map(|d| d.1)
            .fold(f64::INFINITY, f64::min)
            .min(0.0);
        let span_t = (t1 - t0).max(1e-12);
        let span_v = (vmax - vmin).max(1e-300);
        let pts: Vec<egui::Pos2> = data
            .iter()
            .map(|&(t, v)| {
                egui::pos2(
                    rect.left() + ((t - t0) / span_t) as f32 * rect.width(),
                    rect.bottom() - 4.0 - ((v - vmin) / span_v) as f32 * (rect.height() - 8.0),
                )
            })
            .collect();
        p.add(egui::Shape::line(pts, egui::Stroke::new(1.5, colour)));
        p.text(
            rect.right_top() + egui::vec2(-4.0, 2.0),
            egui::Align2::RIGHT_TOP,
            format!("max {vmax:.3e}"),
            egui::FontId::monospace(10.0),
            Color32::GRAY,
        );
    }
    p.text(
        rect.left_top() + egui::vec2(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        label,
        egui::FontId::proportional(11.0),
        Color32::GRAY,
    );
}
