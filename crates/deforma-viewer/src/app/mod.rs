//! The viewer's window loop: input, panel, stepping, drawing, and the screenshot mode.
//!
//! - [`geometry`]: the drawn objects, updated from the simulation's [`deforma::Frame`].
//! - [`input`]: which pointer events reach the camera (none over the panel).
//! - [`status`]: the JSON lines the viewer reports (status, screenshot, `--measure`).

pub mod geometry;
pub mod input;
pub mod status;

use deforma::scene::{Layout, Scene, SceneKind};
use deforma::Simulation;
use three_d::*;

use crate::camera;
use crate::draw;
use crate::panel::{self, Actions, PanelState};
use crate::sim::{self, Figures, Pacer};
use geometry::Geometry;

/// How the viewer starts.
#[derive(Debug, Clone)]
pub struct Options {
    /// The scene to open.
    pub scene: Scene,
    /// The name shown in the built-in scene drop-down.
    pub scene_label: String,
    /// Write the frame buffer here after `frames` frames, then exit (native only).
    pub screenshot: Option<std::path::PathBuf>,
    /// Frames to draw before the screenshot.
    pub frames: u32,
    /// With the screenshot, print where the pins and springs (goal) or surface points (sea)
    /// are on screen too, not only the ball.
    pub points: bool,
    /// Window size in logical pixels.
    pub size: (u32, u32),
    /// Draw this many frames at the wall clock (after 30 warm-up frames), print the measured
    /// frame rate as one JSON line, and exit (native only).
    pub measure: Option<u32>,
    /// Whether file paths can be used for loading and saving.
    pub files: bool,
    /// Input to play (the hidden `--script FILE`, for tests): pointer events at given frames.
    pub script: Vec<input::ScriptStep>,
}

/// Everything the window loop keeps between frames.
struct App {
    edit: Scene,
    running: Scene,
    label: String,
    sim: Simulation,
    figures: Figures,
    pacer: Pacer,
    panel: PanelState,
    camera: Camera,
    orbit: OrbitControl,
    geometry: Geometry,
    frame: u32,
    panel_px: u32,
    hands: crate::hands::Hands,
}

impl App {
    fn new(ctx: &Context, opts: &Options, sim: Simulation, viewport: Viewport) -> App {
        let (pos, target, far) = camera::home(&opts.scene, &sim);
        let camera = camera::camera(viewport, pos, target, far);
        let dist = (pos - target).magnitude();
        let mut app = App {
            edit: opts.scene.clone(),
            running: opts.scene.clone(),
            label: opts.scene_label.clone(),
            sim,
            figures: Figures::default(),
            pacer: Pacer::default(),
            panel: PanelState {
                speed: 1.0,
                follow: true,
                files: opts.files,
                save_path: format!("{}-edited.toml", opts.scene.name),
                ..Default::default()
            },
            camera,
            orbit: OrbitControl::new(target, dist * 0.05, dist * 8.0),
            geometry: Geometry::new(ctx),
            frame: 0,
            panel_px: 0,
            hands: crate::hands::Hands::default(),
        };
        app.figures.observe(&app.sim);
        app.geometry
            .set_eye(app.camera.position(), app.camera.z_far());
        app.geometry.refresh(&app.sim, app.panel.net_style);
        app
    }

    /// Rebuilds the simulation from the edited scene; on failure keeps the running one.
    fn reset(&mut self) {
        if let Err(e) = self.edit.validate() {
            self.panel.message = Some((e.to_string(), true));
            return;
        }
        match sim::new(&self.edit) {
            Ok(s) => {
                let kind_changed = self.edit.kind() != self.running.kind();
                self.sim = s;
                self.running = self.edit.clone();
                self.figures = Figures::default();
                self.figures.observe(&self.sim);
                self.pacer.forget();
                self.panel.pending = false;
                self.hands.clear();
                if kind_changed {
                    self.reset_camera();
                }
            }
            Err(e) => self.panel.message = Some((e, true)),
        }
    }

    fn reset_camera(&mut self) {
        let (pos, target, far) = camera::home(&self.running, &self.sim);
        self.camera = camera::camera(self.camera.viewport(), pos, target, far);
        let d = (pos - target).magnitude();
        self.orbit = OrbitControl::new(target, d * 0.05, d * 8.0);
    }

    /// Replaces the edited scene with a loaded one and rebuilds.
    fn load(&mut self, scene: Scene, label: String) {
        self.edit = scene;
        self.label = label;
        self.panel.save_path = format!("{}-edited.toml", self.edit.name);
        self.reset();
        self.reset_camera();
    }

    fn act(&mut self, a: &Actions) {
        if a.toggle_pause {
            self.panel.paused = !self.panel.paused;
            self.pacer.forget();
        }
        if a.reset {
            self.reset();
        }
        if a.step {
            self.panel.paused = true;
            let mut p = Pacer::unlimited();
            sim::advance(&mut self.sim, &mut p, 1, &mut self.figures);
            self.figures.observe(&self.sim);
        }
        if a.shoot_again {
            sim::shoot_again(&mut self.sim, &self.edit);
            self.figures.error = None;
        }
        if a.reset_camera {
            self.reset_camera();
        }
        if a.toggle_panel {
            self.panel.hidden = !self.panel.hidden;
        }
        if let Some(name) = &a.load_builtin {
            match Scene::builtin(name) {
                Ok(s) => self.load(s, name.clone()),
                Err(e) => self.panel.message = Some((e.to_string(), true)),
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        if a.load_file {
            let path = self.panel.load_path.trim().to_string();
            match std::fs::read_to_string(&path)
                .map_err(|e| format!("cannot read {path}: {e}"))
                .and_then(|t| Scene::from_toml(&t).map_err(|e| format!("{path}: {e}")))
            {
                Ok(s) => {
                    self.load(s, path.clone());
                    self.panel.message = Some((format!("loaded {path}"), false));
                }
                Err(e) => self.panel.message = Some((e, true)),
            }
        }
        #[cfg(not(target_arch = "wasm32"))]
        if a.save_file {
            let path = self.panel.save_path.trim().to_string();
            let scene = crate::hands::saved_scene(&self.edit, &self.hands);
            self.panel.message = Some(match save_scene(&scene, std::path::Path::new(&path)) {
                Ok(()) => (format!("saved {path}: `deforma run {path}` runs it"), false),
                Err(e) => (e, true),
            });
        }
    }

    /// Applies the keyboard: space pause, r reset, s step, c camera, g shoot again, p panel,
    /// 1–7 layouts.
    fn keys(&mut self, events: &mut [Event]) -> Actions {
        let mut a = Actions::default();
        for e in events.iter_mut() {
            if let Event::KeyPress { kind, handled, .. } = e {
                if *handled {
                    continue;
                }
                *handled = true;
                match kind {
                    Key::Space => a.toggle_pause = true,
                    Key::R => a.reset = true,
                    Key::S => a.step = true,
                    Key::C => a.reset_camera = true,
                    Key::G => a.shoot_again = true,
                    Key::P => a.toggle_panel = true,
                    Key::Num1
                    | Key::Num2
                    | Key::Num3
                    | Key::Num4
                    | Key::Num5
                    | Key::Num6
                    | Key::Num7 => {
                        let k = [
                            Key::Num1,
                            Key::Num2,
                            Key::Num3,
                            Key::Num4,
                            Key::Num5,
                            Key::Num6,
                            Key::Num7,
                        ]
                        .iter()
                        .position(|x| x == kind)
                        .unwrap_or(0);
                        if self.edit.kind() == SceneKind::Goal {
                            let mut n = self.edit.net_or_default();
                            n.layout = Layout::ALL[k];
                            self.edit.net = Some(n);
                            a.reset = true;
                        }
                    }
                    _ => *handled = false,
                }
            }
        }
        a
    }
}

/// The scene's viewport: the window `full` right of a panel `panel_px` wide.
pub fn scene_viewport(full: Viewport, panel_px: u32) -> Viewport {
    let x = panel_px.min(full.width.saturating_sub(1));
    Viewport {
        x: full.x + x as i32,
        y: full.y,
        width: full.width - x,
        height: full.height,
    }
}

/// Writes a scene as TOML, whole or not at all, after checking `deforma run` would accept it.
#[cfg(not(target_arch = "wasm32"))]
pub fn save_scene(scene: &Scene, path: &std::path::Path) -> Result<(), String> {
    let text = scene.to_toml_string();
    Scene::from_toml(&text).map_err(|e| format!("not saved: the scene does not validate: {e}"))?;
    let tmp = path.with_extension("toml.partial");
    std::fs::write(&tmp, &text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("cannot write {}: {e}", path.display())
        })
}

/// Opens the window and runs the viewer until it is closed (or the screenshot is taken).
pub fn run(opts: Options) -> Result<(), String> {
    let sim = sim::new(&opts.scene)?;
    let window = Window::new(WindowSettings {
        title: format!("deforma — {}", opts.scene.name),
        initial_size: Some(opts.size),
        // No multisampling: with a software GL (no GPU) it multiplies the cost of every
        // pixel, and the frame rate is what the viewer must keep.
        surface_settings: SurfaceSettings {
            multisamples: 0,
            ..Default::default()
        },
        max_size: if opts.screenshot.is_some() {
            Some(opts.size)
        } else {
            None
        },
        ..Default::default()
    })
    .map_err(|e| format!("cannot open a window: {e}"))?;
    let ctx = window.gl();
    let mut gui = three_d::GUI::new(&ctx);
    let mut app = App::new(&ctx, &opts, sim, window.viewport());
    let screenshot = opts.screenshot.clone();
    #[cfg(not(target_arch = "wasm32"))]
    let frames = opts.frames.max(1);
    #[cfg(not(target_arch = "wasm32"))]
    let points = opts.points;
    let mut measure = opts.measure.map(status::Measure::new);
    let script = opts.script.clone();
    let mut script_at = None;
    window.render_loop(move |mut input| {
        app.frame += 1;
        // 0. A test's scripted pointer events join the frame's own.
        if !script.is_empty() {
            let h = input.viewport.height;
            let ev = input::script_events(&script, app.frame, h, &mut script_at);
            input.events.extend(ev);
        }
        // 1. The panel (it takes the pointer and keyboard events it uses).
        let mut actions = Actions::default();
        let kind = app.running.kind();
        let mut out = panel::PanelOutput {
            width: 0.0,
            edited: false,
        };
        app.panel.recorded = app.hands.events.len();
        gui.update(
            &mut input.events,
            input.accumulated_time,
            input.viewport,
            input.device_pixel_ratio,
            |ui| {
                let scenes = panel::Scenes {
                    edit: &mut app.edit,
                    label: &app.label,
                    kind,
                };
                out = panel::side_panel(ui, &mut app.panel, &app.figures, scenes, &mut actions);
            },
        );
        let edited = out.edited;
        app.hands.tool = app.panel.tool;
        app.panel_px = (out.width * input.device_pixel_ratio).round() as u32;
        // 2. Keys and camera, with what the panel left: no pointer event over the panel
        // reaches the camera.
        let k = app.keys(&mut input.events);
        let vp = scene_viewport(input.viewport, app.panel_px);
        app.camera.set_viewport(vp);
        let acts = app.hands.acts;
        input::hands_input(
            &mut input.events,
            app.panel_px,
            &mut app.camera,
            &mut app.orbit,
            &mut app.hands,
            &mut app.sim,
            &mut [&mut app.edit, &mut app.running],
        );
        if app.panel.paused && app.hands.acts != acts {
            // A cut or a pin while paused shows at once.
            app.figures.observe(&app.sim);
        }
        app.act(&actions);
        app.act(&k);
        if edited {
            match app.edit.validate() {
                Ok(()) => {
                    app.panel.message = None;
                    app.panel.pending = sim::apply_live(&mut app.sim, &app.running, &app.edit);
                }
                Err(e) => app.panel.message = Some((format!("not applied: {e}"), true)),
            }
        }
        // At sea, the camera follows the beach ball.
        let frame = app.sim.frame();
        if let (true, Some(_), Some(b)) = (app.panel.follow, frame.sea, frame.ball) {
            let c = vec3(b.centre[0] as f32, b.centre[1] as f32, b.centre[2] as f32);
            let d = c - app.orbit.target;
            app.camera.translate(d);
            app.orbit.target = c;
        }
        // 3. Step: in screenshot mode a fixed 1/60 s per frame, else the wall clock.
        let elapsed = if screenshot.is_some() {
            1000.0 / 60.0
        } else {
            input.elapsed_time
        };
        app.pacer.speed = app.panel.speed;
        let mut sim_ms = 0.0;
        if !app.panel.paused {
            let due = app.pacer.due(elapsed, app.sim.dt());
            if screenshot.is_some() {
                app.pacer.budget_ms = f64::INFINITY;
            }
            let t0 = app.sim.time();
            let t_sim = crate::clock::now_ms();
            sim::advance(&mut app.sim, &mut app.pacer, due, &mut app.figures);
            sim_ms = crate::clock::now_ms() - t_sim;
            app.figures.realtime = (app.sim.time() - t0) / (elapsed.max(1e-3) * 1e-3);
            app.figures.observe(&app.sim);
        } else {
            app.figures.steps_last_frame = 0;
            app.figures.realtime = 0.0;
        }
        // Frames under a millisecond are a headless page's virtual time, not a frame rate.
        if input.elapsed_time >= 1.0 {
            let inst = 1000.0 / input.elapsed_time;
            app.figures.fps = if app.figures.fps == 0.0 {
                inst
            } else {
                0.9 * app.figures.fps + 0.1 * inst
            };
        }
        // 4. Draw.
        let t_geo = crate::clock::now_ms();
        app.geometry
            .set_eye(app.camera.position(), app.camera.z_far());
        app.geometry.refresh(&app.sim, app.panel.net_style);
        let geometry_ms = crate::clock::now_ms() - t_geo;
        let screen = input.screen();
        let [r, g, b] = draw::BACKGROUND;
        screen.clear(ClearState::color_and_depth(r, g, b, 1.0, 1.0));
        app.geometry.render(&screen, &app.camera, &app.sim.frame());
        screen.write(|| gui.render()).ok();
        #[cfg(target_arch = "wasm32")]
        if app.frame <= 60 || app.frame % 30 == 0 {
            crate::web::report_status(&status::status_json(
                app.frame,
                &app.running,
                &app.figures,
                app.panel_px,
                input.viewport,
            ));
        }
        // 5. The frame-rate measurement.
        if let Some(m) = &mut measure {
            let sample = status::Sample {
                frame: app.frame,
                elapsed_ms: input.elapsed_time,
                stepping_ms: sim_ms,
                geometry_ms,
                time: app.sim.time(),
                steps: app.figures.steps,
            };
            if m.record(&sample) {
                let springs = app.sim.frame().net.map_or(0, |n| n.net.live_springs());
                let surface = app.geometry.net_is_surface();
                println!("{}", m.report(&sample, surface, springs, input.viewport));
                return FrameOutput {
                    exit: true,
                    ..Default::default()
                };
            }
        }
        // 6. Screenshot.
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = &screenshot {
            if app.frame >= frames {
                let v = input.viewport;
                let px: Vec<[u8; 4]> = screen.read_color();
                let mut data = Vec::with_capacity(px.len() * 3);
                for p in &px {
                    data.extend_from_slice(&p[..3]);
                }
                let img = crate::image::Rgb {
                    width: v.width as usize,
                    height: v.height as usize,
                    data,
                };
                match img.save(path) {
                    Ok(()) => println!(
                        "{}",
                        status::screenshot_line(
                            &app.camera,
                            &app.sim,
                            app.frame,
                            app.panel_px,
                            (v.width, v.height),
                            points,
                        )
                    ),
                    Err(e) => eprintln!("error: {e}"),
                }
                return FrameOutput {
                    exit: true,
                    ..Default::default()
                };
            }
        }
        FrameOutput::default()
    });
    Ok(())
}
