//! `cargo xtask serve`: a small static server for `dist/` (also used by the tests).

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context as _, anyhow, bail};

/// The Content-Security-Policy sent with every page: what a strict course site
/// or LMS might send. The widget must work under it (no inline script, no eval,
/// only compiling wasm; nothing loaded from other origins).
pub const CSP: &str = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; \
                       style-src 'self'; img-src 'self' blob: data:; frame-src 'self'; object-src 'none'";

/// `cargo xtask serve [--port N]`.
pub fn serve_command(args: &[String]) -> anyhow::Result<()> {
    let mut port: u16 = 8080;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let value = match arg.as_str() {
            "--port" | "-p" => it
                .next()
                .cloned()
                .ok_or_else(|| anyhow!("--port needs a number"))?,
            a if a.starts_with("--port=") => a.trim_start_matches("--port=").to_owned(),
            other => bail!("unknown argument '{other}' (usage: cargo xtask serve [--port N])"),
        };
        port = value
            .parse()
            .with_context(|| format!("--port expects a number from 0 to 65535, got '{value}'"))?;
    }
    crate::build::build()?;
    let dist = crate::process::workspace_root().join("dist");
    let server = bind(port)?;
    println!(
        "Serving {} on {}  (Ctrl-C to stop)",
        dist.display(),
        url_of(&server)?
    );
    serve_forever(&server, &dist);
    Ok(())
}

/// Binds a server on 127.0.0.1 (`port` 0: a free port).
pub fn bind(port: u16) -> anyhow::Result<tiny_http::Server> {
    tiny_http::Server::http(("127.0.0.1", port))
        .map_err(|e| anyhow!("cannot listen on 127.0.0.1:{port}: {e}"))
}

/// `http://127.0.0.1:PORT/` of a bound server.
pub fn url_of(server: &tiny_http::Server) -> anyhow::Result<String> {
    let addr = server
        .server_addr()
        .to_ip()
        .ok_or_else(|| anyhow!("the server is not on an IP address"))?;
    Ok(format!("http://{addr}/"))
}

/// Serves `dist` in a background thread; returns the base URL.
pub fn spawn(dist: PathBuf) -> anyhow::Result<String> {
    let server = Arc::new(bind(0)?);
    let url = url_of(&server)?;
    std::thread::spawn(move || serve_forever(&server, &dist));
    Ok(url)
}

/// Answers requests until the process ends.
pub fn serve_forever(server: &tiny_http::Server, dist: &Path) {
    // One thread per request: answering one at a time, a large body that the
    // browser reads slowly (a wasm its streaming compiler consumes) held every
    // other request of the page behind it, and a page load could stall for 30 s.
    for request in server.incoming_requests() {
        let dist = dist.to_path_buf();
        std::thread::spawn(move || {
            let response = respond(&dist, request.url());
            if let Err(e) = request.respond(response) {
                eprintln!("serve: could not answer: {e}");
            }
        });
    }
}

fn header(name: &str, value: &str) -> Option<tiny_http::Header> {
    tiny_http::Header::from_bytes(name.as_bytes(), value.as_bytes()).ok()
}

fn respond(dist: &Path, url: &str) -> tiny_http::Response<std::io::Cursor<Vec<u8>>> {
    let path = url.split(['?', '#']).next().unwrap_or("/");
    let Some(file) = resolve(dist, path) else {
        return tiny_http::Response::from_string("404 not found").with_status_code(404);
    };
    let Ok(bytes) = std::fs::read(&file) else {
        return tiny_http::Response::from_string("404 not found").with_status_code(404);
    };
    let mime = mime_type(&file);
    // Send Content-Length, never chunked: the loader's progress bar shows
    // "x MB of y MB" from it (tiny_http chunks bodies over 32 kB by default).
    let mut response = tiny_http::Response::from_data(bytes).with_chunked_threshold(usize::MAX);
    let headers = [
        header("Content-Type", mime),
        // Never cached, hashed names or not: a rebuild shows at once, and each
        // test's downloads are its own. A host sends the headers of
        // docs/authoring.md instead (tests/cache.test.mjs serves those).
        header("Cache-Control", "no-store"),
        header("X-Content-Type-Options", "nosniff"),
        mime.starts_with("text/html")
            .then(|| header("Content-Security-Policy", CSP))
            .flatten(),
    ];
    for h in headers.into_iter().flatten() {
        response.add_header(h);
    }
    response
}

/// Maps a URL path to a file in `dist`, refusing anything that leaves it.
fn resolve(dist: &Path, url_path: &str) -> Option<PathBuf> {
    let decoded = percent_decode(url_path);
    let mut out = dist.to_path_buf();
    for c in Path::new(decoded.trim_start_matches('/')).components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            _ => return None,
        }
    }
    if out.is_dir() {
        out.push("index.html");
    }
    out.is_file().then_some(out)
}

fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && let Some(hex) = bytes.get(i + 1..i + 3)
            && let Some(b) = std::str::from_utf8(hex)
                .ok()
                .and_then(|h| u8::from_str_radix(h, 16).ok())
        {
            out.push(b);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The MIME type for a file of the site (`application/wasm` for streaming compilation).
pub fn mime_type(path: &Path) -> &'static str {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or_default()
    {
        "html" => "text/html; charset=utf-8",
        "js" | "mjs" => "text/javascript; charset=utf-8",
        "wasm" => "application/wasm",
        "css" => "text/css; charset=utf-8",
        "json" | "map" => "application/json",
        "ts" => "text/plain; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "ico" => "image/x-icon",
        "txt" | "md" => "text/plain; charset=utf-8",
        _ => "application/octet-stream",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mime_types() {
        assert_eq!(
            mime_type(Path::new("a/mat4lab_web_webgpu_bg.18f05828.wasm")),
            "application/wasm"
        );
        assert!(mime_type(Path::new("mat4lab.js")).starts_with("text/javascript"));
        assert!(
            mime_type(Path::new("mat4lab_web_webgpu.5ce9f639.js")).starts_with("text/javascript")
        );
        assert!(mime_type(Path::new("index.html")).starts_with("text/html"));
    }

    #[test]
    fn paths_cannot_leave_dist() {
        let dist = std::env::temp_dir();
        assert!(resolve(&dist, "/../etc/passwd").is_none());
        assert!(resolve(&dist, "/%2e%2e/etc/passwd").is_none());
    }
}
