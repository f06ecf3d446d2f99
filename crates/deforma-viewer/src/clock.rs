//! A millisecond clock that works natively and in the browser (where `std::time::Instant`
//! is not available on `wasm32-unknown-unknown`).

/// Milliseconds since an arbitrary start.
#[cfg(not(target_arch = "wasm32"))]
pub fn now_ms() -> f64 {
    use std::sync::OnceLock;
    use std::time::Instant;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

#[cfg(target_arch = "wasm32")]
mod web {
    use wasm_bindgen::prelude::*;
    #[wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(js_namespace = performance, js_name = now)]
        pub fn performance_now() -> f64;
    }
}

/// Milliseconds since an arbitrary start.
#[cfg(target_arch = "wasm32")]
pub fn now_ms() -> f64 {
    web::performance_now()
}
