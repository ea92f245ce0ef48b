//! "Save view as PNG" on the web: the browser encodes the pixels (an
//! `ImageData` on a 2D canvas, then `toBlob("image/png")`) and downloads them
//! through an `<a download>` click, so the wasm carries no PNG encoder.

use wasm_bindgen::Clamped;
use wasm_bindgen::prelude::*;

/// The name the browser saves the view under.
const FILE_NAME: &str = "mat4lab-view.png";

/// How long the blob URL stays valid after the click, ms (the download reads
/// it asynchronously; revoking it at once can cancel the download).
const REVOKE_AFTER_MS: i32 = 30_000;

/// The app's PNG sink on the web: downloads the view as `mat4lab-view.png`.
/// A failure is logged to the console (there is nothing else to undo).
pub fn sink() -> mat4lab_ui::PngSink {
    Box::new(|width, height, rgba| {
        if let Err(e) = encode_and_download(width, height, &rgba) {
            log::error!("Mat4 Lab: could not save the view as PNG: {e:?}");
        }
    })
}

fn js_error(message: &str) -> JsValue {
    js_sys::Error::new(message).into()
}

fn document() -> Result<web_sys::Document, JsValue> {
    web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| js_error("no document"))
}

fn encode_and_download(width: u32, height: u32, rgba: &[u8]) -> Result<(), JsValue> {
    let canvas: web_sys::HtmlCanvasElement = document()?.create_element("canvas")?.dyn_into()?;
    canvas.set_width(width);
    canvas.set_height(height);
    let context: web_sys::CanvasRenderingContext2d = canvas
        .get_context("2d")?
        .ok_or_else(|| js_error("no 2D canvas context"))?
        .dyn_into()?;
    let image = web_sys::ImageData::new_with_u8_clamped_array_and_sh(Clamped(rgba), width, height)?;
    context.put_image_data(&image, 0, 0)?;
    let on_blob = Closure::once_into_js(|blob: Option<web_sys::Blob>| {
        if let Err(e) = download(blob) {
            log::error!("Mat4 Lab: could not save the view as PNG: {e:?}");
        }
    });
    canvas.to_blob_with_type(on_blob.unchecked_ref(), "image/png")
}

fn download(blob: Option<web_sys::Blob>) -> Result<(), JsValue> {
    let blob = blob.ok_or_else(|| js_error("the browser could not encode the PNG"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let link: web_sys::HtmlAnchorElement = document()?.create_element("a")?.dyn_into()?;
    link.set_href(&url);
    link.set_download(FILE_NAME);
    link.click();
    // Info, so past `release_max_level_warn`: the browser test reads this line.
    web_sys::console::info_1(&format!("Mat4 Lab: downloading the view as {FILE_NAME}").into());
    let revoke = Closure::once_into_js(move || {
        // Only frees memory; an error has nowhere better to go.
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    let window = web_sys::window().ok_or_else(|| js_error("no window"))?;
    window.set_timeout_with_callback_and_timeout_and_arguments_0(
        revoke.unchecked_ref(),
        REVOKE_AFTER_MS,
    )?;
    Ok(())
}
