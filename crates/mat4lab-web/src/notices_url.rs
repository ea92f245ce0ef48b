//! Where the Settings menu's "Third-party notices" links on the web: the
//! `THIRD-PARTY-NOTICES.html` that `cargo xtask build` puts beside the loader
//! and the wasm, so its URL is resolved against wasm-bindgen's glue module
//! (`import.meta.url`), which sits in that folder too. A relative link would
//! resolve against the course page instead, which may be anywhere.

use wasm_bindgen::prelude::*;

#[wasm_bindgen]
extern "C" {
    /// `import.meta.url` of the glue module that imports this wasm.
    #[wasm_bindgen(thread_local_v2, js_namespace = ["import", "meta"], js_name = url)]
    static GLUE_URL: JsValue;
}

/// The notices' absolute URL (the file name alone if the glue's URL is unknown).
pub fn notices() -> mat4lab_ui::Notices {
    let file = mat4lab_ui::NOTICES_FILE;
    let url = GLUE_URL
        .with(JsValue::as_string)
        .and_then(|base| web_sys::Url::new_with_base(file, &base).ok())
        .map_or_else(|| file.to_owned(), |u| u.href());
    mat4lab_ui::Notices::Url(url)
}
