//! # deforma-viewer
//!
//! The interactive viewer of the deforma simulations, on the desktop (a window) and in the
//! browser (the same code built for `wasm32-unknown-unknown`). The simulation is the library's,
//! unchanged: this crate only paces it, draws it and edits its scene.
//!
//! - [`sim`]: the running simulator, its pacing, the live figures and which edits need a reset
//!   (no graphics: tested alone).
//! - [`draw`]: the state as three-d objects (springs coloured by strain, pins, the ball).
//! - [`panel`]: the egui side panel.
//! - [`app`]: the window loop, keyboard, screenshot mode.
#![warn(missing_docs)]

pub mod app;
pub mod clock;
pub mod draw;
pub mod image;
pub mod panel;
pub mod sim;

pub use app::{run, Options};

use deforma::scene::Scene;

/// Loads a scene for the viewer: a built-in name, or a path to a TOML file (native only), with
/// `KEY=VALUE` overrides applied. Returns the scene and the label shown for it.
pub fn load_scene(spec: &str, set: &[String]) -> Result<(Scene, String), String> {
    let looks_like_path = spec.ends_with(".toml") || spec.contains('/');
    if looks_like_path || Scene::builtin_text(spec).is_err() && std::path::Path::new(spec).is_file()
    {
        let text = std::fs::read_to_string(spec)
            .map_err(|e| format!("cannot read scene file {spec}: {e}"))?;
        let s = Scene::from_toml_with(&text, set).map_err(|e| format!("{spec}: {e}"))?;
        Ok((s, spec.to_string()))
    } else {
        let s = Scene::from_toml_with(Scene::builtin_text(spec).map_err(|e| e.to_string())?, set)
            .map_err(|e| e.to_string())?;
        Ok((s, spec.to_string()))
    }
}

/// The browser entry point: opens the viewer on the canvas of the page, on the `goal` scene or
/// the one named by the page's `?scene=NAME`.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen(start)]
pub fn web_main() {
    let name = web_scene_name().unwrap_or_else(|| "goal".to_string());
    let (scene, label) = load_scene(&name, &[])
        .or_else(|_| load_scene("goal", &[]))
        .expect("the goal scene is built in");
    let opts = Options {
        scene,
        scene_label: label,
        screenshot: None,
        frames: 0,
        size: (1280, 720),
        files: false,
    };
    if let Err(e) = run(opts) {
        web::report_error(&e);
    }
}

#[cfg(target_arch = "wasm32")]
fn web_scene_name() -> Option<String> {
    let q = web::location_search();
    q.trim_start_matches('?')
        .split('&')
        .find_map(|kv| kv.strip_prefix("scene=").map(str::to_string))
}

/// What the page's script provides to the wasm module.
#[cfg(target_arch = "wasm32")]
pub mod web {
    use wasm_bindgen::prelude::*;
    #[wasm_bindgen]
    extern "C" {
        /// `window.location.search`, through the page's `deformaLocationSearch()`.
        #[wasm_bindgen(js_name = deformaLocationSearch)]
        pub fn location_search() -> String;
        /// Shows an error on the page (`deformaError(text)`).
        #[wasm_bindgen(js_name = deformaError)]
        pub fn report_error(text: &str);
        /// Reports the viewer's status to the page (`deformaStatus(json)`), once a second.
        #[wasm_bindgen(js_name = deformaStatus)]
        pub fn report_status(json: &str);
    }
}
