//! Render a self-contained HTML page in a real headless Chromium (Debian's `chromium`,
//! installed by `.ci/browser-up.sh`), take a screenshot, and report what the page tried to
//! load from outside.
//!
//! External loads are caught two ways:
//! * a fake HTTP proxy on 127.0.0.1 in the test process, through which Chromium sends every
//!   http(s) request (`--proxy-server`, with `<-loopback>` so that localhost goes through it
//!   too); it records the first request line of each connection (`GET http://…` or
//!   `CONNECT host:443`) and answers 502. No DNS look-up is needed: the proxy gets the names.
//! * a static scan of the DOM after load (`--dump-dom`) for `src`/`href`/`srcset`/`poster`/
//!   `data` attributes and CSS `url(…)` that are not `data:` or `#fragment`, which also catches
//!   `file://` and relative references (they never reach the proxy). Reported with the prefix
//!   `static:`.
//!
//! Chromium itself makes background requests even with `--disable-background-networking`
//! (component updater, sign-in, network time, and hosts that change with its version), so a
//! list of known hosts cannot keep them apart. Instead a proxied request counts against the
//! page only when its host is named in the page (its source or its DOM after load); every other
//! request is Chromium's own and is kept in [`Rendered::browser_background`], informational.
//! A self-contained page names no host, so any host it loads from is one it names.

use std::io::{BufReader, Cursor, Read, Write};
use std::net::{Shutdown, TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Longest one Chromium run may take before it is killed.
pub const CHROMIUM_TIMEOUT: Duration = Duration::from_secs(60);

/// A rendered page.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The screenshot as PNG bytes.
    pub png: Vec<u8>,
    /// Screenshot size in pixels (as decoded from the PNG).
    pub width: u32,
    pub height: u32,
    /// What the page tried to load from outside: proxy request lines (`GET http://…`,
    /// `CONNECT host:443`), then `static:<attribute or url()>=<reference>` from the DOM scan.
    /// Empty for a self-contained page.
    pub external_requests: Vec<String>,
    /// Requests to hosts the page does not name: Chromium's own traffic; informational.
    pub browser_background: Vec<String>,
    /// Number of distinct RGBA values in the screenshot.
    pub distinct_colours: usize,
    /// Fraction of pixels that differ from the top-left (background) pixel.
    pub non_background_fraction: f64,
}

/// The Chromium binary: `$WEATHERLY_CHROMIUM`, else `/usr/bin/chromium`, else `chromium` on
/// `PATH`. None when chromium is not installed.
pub fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("WEATHERLY_CHROMIUM") {
        let p = PathBuf::from(p);
        return p.is_file().then_some(p);
    }
    let default = PathBuf::from("/usr/bin/chromium");
    if default.is_file() {
        return Some(default);
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("chromium"))
            .find(|p| p.is_file())
    })
}

/// Render `html` (a local file) at `width`×`height` CSS pixels in headless Chromium.
pub fn render(html: &Path, width: u32, height: u32) -> Result<Rendered, String> {
    let exe = chromium().ok_or("chromium not found (run .ci/browser-up.sh)")?;
    let html = html
        .canonicalize()
        .map_err(|e| format!("HTML file {}: {e}", html.display()))?;
    let url = file_url(&html)?;
    let work = TempDir::new()?;
    let proxy = Proxy::start()?;

    let shot = work.path.join("shot.png");
    let mut args = base_args(&work.path.join("profile-shot"), proxy.port)?;
    args.push(format!("--screenshot={}", shot.display()));
    args.push(format!("--window-size={width},{height}"));
    args.push(url.clone());
    run_chromium(&exe, &args, &work.path, "screenshot")?;
    let png = std::fs::read(&shot)
        .map_err(|e| format!("chromium wrote no screenshot {}: {e}", shot.display()))?;

    let mut args = base_args(&work.path.join("profile-dom"), proxy.port)?;
    args.push("--dump-dom".to_string());
    args.push(url);
    let dom = run_chromium(&exe, &args, &work.path, "dump-dom")?;

    let source =
        std::fs::read_to_string(&html).map_err(|e| format!("HTML file {}: {e}", html.display()))?;
    let (mut external_requests, mut browser_background) =
        split_page_requests(proxy.stop()?, &format!("{source}\n{dom}"));
    external_requests.dedup_all();
    // Their query strings are one-off keys: keep method and address only.
    for line in &mut browser_background {
        if let Some(q) = line.find('?') {
            line.truncate(q);
        }
    }
    browser_background.dedup_all();
    external_requests.extend(
        static_references(&dom)
            .into_iter()
            .map(|r| format!("static:{r}")),
    );

    let image = decode(&png)?;
    Ok(Rendered {
        width: image.width,
        height: image.height,
        distinct_colours: image.distinct_colours(),
        non_background_fraction: image.non_background_fraction(),
        png,
        external_requests,
        browser_background,
    })
}

/// Splits proxied request lines into those whose host `page` (its source and DOM) names,
/// which the page made, and the rest, Chromium's own.
pub fn split_page_requests(lines: Vec<String>, page: &str) -> (Vec<String>, Vec<String>) {
    let named = page.to_ascii_lowercase();
    lines
        .into_iter()
        .partition(|line| request_host(line).is_some_and(|host| named.contains(&host)))
}

/// The host of a proxied request line (`CONNECT host:443 HTTP/1.1`, `GET http://host/… HTTP/1.1`),
/// lower-cased, without the port. None for a line that names no host, which is then counted as
/// Chromium's own.
pub fn request_host(line: &str) -> Option<String> {
    let mut words = line.split_whitespace();
    let method = words.next()?;
    let target = words.next()?;
    let authority = if method.eq_ignore_ascii_case("CONNECT") {
        target
    } else {
        let rest = target.split_once("://")?.1;
        rest.split(['/', '?', '#']).next()?
    };
    let authority = authority.rsplit('@').next()?;
    let host = match authority.strip_prefix('[') {
        Some(v6) => v6.split(']').next()?,
        None => authority.split(':').next()?,
    };
    (!host.is_empty()).then(|| host.to_ascii_lowercase())
}

trait DedupAll {
    fn dedup_all(&mut self);
}

impl DedupAll for Vec<String> {
    /// Remove repeats, keeping the first occurrence and the order.
    fn dedup_all(&mut self) {
        let mut seen = std::collections::HashSet::new();
        self.retain(|s| seen.insert(s.clone()));
    }
}

fn file_url(path: &Path) -> Result<String, String> {
    let s = path
        .to_str()
        .ok_or_else(|| format!("path is not UTF-8: {}", path.display()))?;
    let mut url = String::from("file://");
    for b in s.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                url.push(b as char)
            }
            _ => url.push_str(&format!("%{b:02X}")),
        }
    }
    Ok(url)
}

fn base_args(profile: &Path, proxy_port: u16) -> Result<Vec<String>, String> {
    std::fs::create_dir(profile)
        .map_err(|e| format!("creating profile dir {}: {e}", profile.display()))?;
    Ok([
        "--headless",
        "--no-sandbox", // tests run as root, where Chromium's sandbox refuses to start
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
        // --screenshot and --dump-dom wait for the load event, not for timers; let the page's
        // scripts run up to 2 s of virtual time first (fast-forwarded, not waited for).
        "--virtual-time-budget=2000",
        "--proxy-bypass-list=<-loopback>",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([
        format!("--user-data-dir={}", profile.display()),
        format!("--proxy-server=http://127.0.0.1:{proxy_port}"),
    ])
    .collect())
}

/// Run Chromium (in its own process group, killed whole on time-out); returns its stdout.
fn run_chromium(exe: &Path, args: &[String], work: &Path, what: &str) -> Result<String, String> {
    use std::os::unix::process::CommandExt;
    let out_path = work.join(format!("{what}.stdout"));
    let err_path = work.join(format!("{what}.stderr"));
    let out =
        std::fs::File::create(&out_path).map_err(|e| format!("{}: {e}", out_path.display()))?;
    let err =
        std::fs::File::create(&err_path).map_err(|e| format!("{}: {e}", err_path.display()))?;
    let mut child = Command::new(exe)
        .args(args)
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .process_group(0)
        .spawn()
        .map_err(|e| format!("starting {}: {e}", exe.display()))?;
    let deadline = Instant::now() + CHROMIUM_TIMEOUT;
    let status: ExitStatus = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
            Ok(None) => {
                // Not reaped yet, so the group id is still ours: kill the launcher script,
                // the browser and its renderers together.
                kill_group(child.id());
                let _ = child.wait();
                return Err(format!(
                    "chromium {what} did not finish within {} s and was killed; stderr:\n{}",
                    CHROMIUM_TIMEOUT.as_secs(),
                    tail(&err_path)
                ));
            }
            Err(e) => {
                kill_group(child.id());
                return Err(format!("waiting for chromium {what}: {e}"));
            }
        }
    };
    if !status.success() {
        return Err(format!(
            "chromium {what} failed ({status}); stderr:\n{}",
            tail(&err_path)
        ));
    }
    std::fs::read_to_string(&out_path).map_err(|e| format!("{}: {e}", out_path.display()))
}

fn kill_group(pgid: u32) {
    let _ = Command::new("kill")
        .args(["-KILL", "--", &format!("-{pgid}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status();
}

/// Last lines of a log file, without Chromium's D-Bus noise.
fn tail(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().filter(|l| !l.contains("dbus")).collect();
    lines[lines.len().saturating_sub(30)..].join("\n")
}

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir {
    path: PathBuf,
}

impl TempDir {
    fn new() -> Result<TempDir, String> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let nanos = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let path = std::env::temp_dir().join(format!(
            "weatherly-browser-{}-{}-{nanos}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir(&path).map_err(|e| format!("creating {}: {e}", path.display()))?;
        Ok(TempDir { path })
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// A fake HTTP proxy that records the first line of every request and answers 502.
struct Proxy {
    port: u16,
    stop: Arc<AtomicBool>,
    seen: Arc<Mutex<Vec<String>>>,
    thread: Option<JoinHandle<()>>,
}

impl Proxy {
    fn start() -> Result<Proxy, String> {
        let listener =
            TcpListener::bind("127.0.0.1:0").map_err(|e| format!("binding proxy: {e}"))?;
        let port = listener
            .local_addr()
            .map_err(|e| format!("proxy address: {e}"))?
            .port();
        let stop = Arc::new(AtomicBool::new(false));
        let seen = Arc::new(Mutex::new(Vec::new()));
        let thread = {
            let (stop, seen) = (stop.clone(), seen.clone());
            std::thread::spawn(move || {
                for conn in listener.incoming() {
                    // Connections queued before the wake-up one are still served, in order.
                    if stop.load(Ordering::SeqCst) {
                        break;
                    }
                    if let Ok(conn) = conn
                        && let Some(line) = answer(conn)
                        && let Ok(mut seen) = seen.lock()
                    {
                        seen.push(line);
                    }
                }
            })
        };
        Ok(Proxy {
            port,
            stop,
            seen,
            thread: Some(thread),
        })
    }

    /// Stop the proxy and return the request lines it saw, in order.
    fn stop(mut self) -> Result<Vec<String>, String> {
        self.shut_down();
        let seen = self.seen.lock().map_err(|_| "proxy thread panicked")?;
        Ok(seen.clone())
    }

    fn shut_down(&mut self) {
        if let Some(thread) = self.thread.take() {
            self.stop.store(true, Ordering::SeqCst);
            // Wake the blocking accept().
            let _ = TcpStream::connect(("127.0.0.1", self.port));
            let _ = thread.join();
        }
    }
}

impl Drop for Proxy {
    fn drop(&mut self) {
        self.shut_down();
    }
}

/// Read the request head's first line, answer 502, close.
fn answer(mut conn: TcpStream) -> Option<String> {
    let _ = conn.set_read_timeout(Some(Duration::from_secs(2)));
    let mut head = Vec::new();
    let mut buf = [0u8; 1024];
    while !head.windows(2).any(|w| w == b"\r\n") && head.len() < 16 * 1024 {
        match conn.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => head.extend_from_slice(&buf[..n]),
        }
    }
    let _ = conn
        .write_all(b"HTTP/1.1 502 Bad Gateway\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
    let _ = conn.shutdown(Shutdown::Both);
    let text = String::from_utf8_lossy(&head);
    let line = text.split("\r\n").next().unwrap_or("").trim();
    (!line.is_empty()).then(|| line.to_string())
}

/// References in the DOM that load something from outside the document: attribute values of
/// `src`, `href` (not on `<a>`/`<area>`, which are links, not loads), `xlink:href`, `srcset`,
/// `poster`, `data`, `background`, and every CSS `url(…)`, unless `data:`, `#fragment`,
/// `about:blank` or `javascript:`.
pub fn static_references(html: &str) -> Vec<String> {
    let mut found = Vec::new();
    let bytes = html.as_bytes();
    let mut i = 0;
    while let Some(off) = html[i..].find('<') {
        let start = i + off + 1;
        let name_end = html[start..]
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .map_or(html.len(), |n| start + n);
        let tag = html[start..name_end].to_ascii_lowercase();
        // Find the end of the tag, skipping quoted '>'.
        let mut j = name_end;
        let mut quote = None;
        while j < bytes.len() {
            match (quote, bytes[j]) {
                (None, b'>') => break,
                (None, q @ (b'"' | b'\'')) => quote = Some(q),
                (Some(q), c) if c == q => quote = None,
                _ => {}
            }
            j += 1;
        }
        if !tag.starts_with('!') && !tag.starts_with('/') && !tag.is_empty() {
            for (attr, value) in attributes(&html[name_end..j]) {
                let loads = match attr.as_str() {
                    "href" => tag != "a" && tag != "area",
                    "src" | "xlink:href" | "poster" | "data" | "background" => true,
                    "srcset" => {
                        for url in srcset_urls(&value) {
                            if is_external(url) {
                                found.push(format!("srcset={url}"));
                            }
                        }
                        false
                    }
                    _ => false,
                };
                if loads && is_external(&value) {
                    found.push(format!("{attr}={value}"));
                }
            }
        }
        i = j.min(html.len());
        if i >= html.len() {
            break;
        }
    }
    // CSS url(...) anywhere: <style> contents and style attributes.
    let lower = html.to_ascii_lowercase();
    let mut k = 0;
    while let Some(off) = lower[k..].find("url(") {
        let start = k + off + 4;
        let end = html[start..].find(')').map_or(html.len(), |n| start + n);
        let url = html[start..end]
            .trim()
            .trim_matches(|c| c == '"' || c == '\'' || c == ' ');
        let url = url.replace("&quot;", "");
        if is_external(&url) {
            found.push(format!("url({url})"));
        }
        k = end;
    }
    found.dedup_all();
    found
}

/// The URLs of a `srcset` value. A URL runs to the next whitespace (it may hold commas, as
/// `data:` URLs do); its descriptors run to the next comma.
fn srcset_urls(value: &str) -> Vec<&str> {
    let mut urls = Vec::new();
    let mut rest = value;
    loop {
        rest = rest.trim_start_matches(|c: char| c.is_whitespace() || c == ',');
        if rest.is_empty() {
            break;
        }
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let raw = &rest[..end];
        rest = &rest[end..];
        if raw.ends_with(',') {
            // No descriptors.
            urls.push(raw.trim_end_matches(','));
            continue;
        }
        urls.push(raw);
        // Skip the descriptors up to the next comma.
        rest = rest.find(',').map_or("", |n| &rest[n + 1..]);
    }
    urls
}

fn is_external(reference: &str) -> bool {
    let r = reference.trim().to_ascii_lowercase();
    !(r.is_empty()
        || r.starts_with('#')
        || r.starts_with("data:")
        || r == "about:blank"
        || r.starts_with("javascript:"))
}

/// `name=value` pairs of a tag's attribute text (names lower-cased; entity `&amp;` decoded).
fn attributes(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        while i < chars.len() && (chars[i].is_whitespace() || chars[i] == '/') {
            i += 1;
        }
        let name_start = i;
        while i < chars.len() && !chars[i].is_whitespace() && !matches!(chars[i], '=' | '/') {
            i += 1;
        }
        let name: String = chars[name_start..i]
            .iter()
            .collect::<String>()
            .to_ascii_lowercase();
        while i < chars.len() && chars[i].is_whitespace() {
            i += 1;
        }
        if i < chars.len() && chars[i] == '=' {
            i += 1;
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            let value: String = if i < chars.len() && matches!(chars[i], '"' | '\'') {
                let q = chars[i];
                i += 1;
                let v_start = i;
                while i < chars.len() && chars[i] != q {
                    i += 1;
                }
                let v = chars[v_start..i].iter().collect();
                i += 1;
                v
            } else {
                let v_start = i;
                while i < chars.len() && !chars[i].is_whitespace() {
                    i += 1;
                }
                chars[v_start..i].iter().collect()
            };
            out.push((name, value.replace("&amp;", "&")));
        } else if name.is_empty() {
            i += 1;
        }
    }
    out
}

/// A decoded screenshot, as RGBA8.
struct Image {
    width: u32,
    height: u32,
    rgba: Vec<[u8; 4]>,
}

impl Image {
    fn distinct_colours(&self) -> usize {
        self.rgba
            .iter()
            .collect::<std::collections::HashSet<_>>()
            .len()
    }

    fn non_background_fraction(&self) -> f64 {
        let Some(background) = self.rgba.first() else {
            return 0.0;
        };
        let differing = self.rgba.iter().filter(|p| *p != background).count();
        differing as f64 / self.rgba.len() as f64
    }
}

fn decode(png_bytes: &[u8]) -> Result<Image, String> {
    let mut decoder = png::Decoder::new(BufReader::new(Cursor::new(png_bytes)));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder
        .read_info()
        .map_err(|e| format!("screenshot is not a PNG: {e}"))?;
    let size = reader
        .output_buffer_size()
        .ok_or("screenshot PNG too large to decode")?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("decoding screenshot PNG: {e}"))?;
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => return Err("PNG palette was not expanded".to_string()),
    };
    let mut rgba = Vec::with_capacity(info.width as usize * info.height as usize);
    for row in buf.chunks(info.line_size).take(info.height as usize) {
        for px in row[..info.width as usize * channels].chunks_exact(channels) {
            rgba.push(match *px {
                [g] => [g, g, g, 255],
                [g, a] => [g, g, g, a],
                [r, g, b] => [r, g, b, 255],
                [r, g, b, a] => [r, g, b, a],
                _ => unreachable!("chunks_exact of 1..=4"),
            });
        }
    }
    Ok(Image {
        width: info.width,
        height: info.height,
        rgba,
    })
}
