//! The page's JS glue that the panels and exports need, below them (and below `web/`, the
//! wasm entry, which the panels do not import): calling a function `web/loader.js` or
//! `web/atlas.js` defines (`call_page`), a download, the page's address and its address bar.
//! Natively: the address is `index.html#…` and the address bar is nothing.

#[cfg(target_arch = "wasm32")]
use eframe::wasm_bindgen::{JsCast as _, JsValue};

/// Call the page's `window[name](...args)` (a function `web/loader.js` defines).
///
/// # Errors
/// No such function, or it threw (the message, one line).
#[cfg(target_arch = "wasm32")]
pub fn call_page(name: &str, args: &[JsValue]) -> Result<JsValue, String> {
    let window = web_sys::window().ok_or("no window")?;
    let f = js_sys::Reflect::get(&window, &JsValue::from_str(name))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .ok_or_else(|| format!("window.{name} is not a function"))?;
    let list: js_sys::Array = args.iter().collect();
    f.apply(&JsValue::NULL, &list)
        .map_err(|e| format!("window.{name}: {}", one_line(&e)))
}

/// A JS exception or value as one line of text.
#[must_use]
#[cfg(target_arch = "wasm32")]
pub fn one_line(e: &JsValue) -> String {
    e.as_string()
        .or_else(|| {
            e.dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{e:?}"))
        .replace('\n', " ")
}

/// Hand a file to the page to download: `window.rotorpathDownload(name, mime, bytes)`
/// (`web/atlas.js`: a Blob URL clicked through a hidden link). The atlas's exports use it too.
///
/// # Errors
/// No such function in the page, or it threw (one line).
#[cfg(target_arch = "wasm32")]
pub fn download_bytes(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    call_page(
        "rotorpathDownload",
        &[
            JsValue::from_str(name),
            JsValue::from_str(mime),
            js_sys::Uint8Array::from(bytes).into(),
        ],
    )
    .map(|_| ())
}

/// The page's address (without its fragment) followed by `#fragment`; natively a relative
/// `index.html#…`.
#[must_use]
pub fn page_url(fragment: &str) -> String {
    #[cfg(target_arch = "wasm32")]
    let base = js_sys::Function::new_no_args("return location.href.split('#')[0]")
        .call0(&eframe::wasm_bindgen::JsValue::NULL)
        .ok()
        .and_then(|href| href.as_string())
        .unwrap_or_default();
    #[cfg(not(target_arch = "wasm32"))]
    let base = "index.html".to_owned();
    format!("{base}#{fragment}")
}

/// Show `fragment` in the address bar without reloading or adding a history entry (the page
/// only; natively nothing).
pub fn show_in_address_bar(fragment: &str) {
    #[cfg(target_arch = "wasm32")]
    {
        let replace = js_sys::Function::new_with_args("h", "history.replaceState(null, '', h)");
        // A browser that refuses (sandboxed frame) keeps its address; the link is copied anyway.
        let _ = replace.call1(
            &eframe::wasm_bindgen::JsValue::NULL,
            &eframe::wasm_bindgen::JsValue::from_str(&format!("#{fragment}")),
        );
    }
    #[cfg(not(target_arch = "wasm32"))]
    let _ = fragment;
}

/// Save a file: in the page a download ([`download_bytes`]), natively a file of that name in
/// the working directory. The atlas's and the ensemble's exports.
///
/// # Errors
/// The page refused, or the file cannot be written (one line).
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    #[cfg(target_arch = "wasm32")]
    return download_bytes(name, mime, bytes);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = mime;
        std::fs::write(name, bytes).map_err(|e| format!("{name}: cannot write: {e}"))
    }
}
