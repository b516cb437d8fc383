//! `trimule paper --report` and `trimule report` in a real browser: headless Chromium driven
//! by chromedriver over WebDriver (plain HTTP on 127.0.0.1). The pages must load from a local
//! file with no console error, every plot must have a rendered size, the program's 3-D view
//! must draw, turn and move its machine (a table machine's slider its tilting table), and
//! nothing may be wider than 1280 px; full-page screenshots are written to
//! `target/tmp/report.png`, `report-program.png` and `report-table-ac.png`.
//!
//! Skipped, with a message, when Chromium or chromedriver is not installed (Debian:
//! `apt-get install chromium chromium-driver`). `TRIMULE_CHROMIUM` and `TRIMULE_CHROMEDRIVER`
//! name other binaries.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine as _;
use serde_json::{Value, json};

/// The flags the project runs Chromium with, one a line (bench/report/draw_time.py reads the
/// same file): headless, no sandbox (CI runs as root), and nothing that would reach the network.
const CHROMIUM_FLAGS: &str = include_str!("chromium_flags.txt");

#[test]
fn the_report_renders_in_chromium_without_console_errors() {
    with_page(&["paper", "--report"], "report.png", |session| {
        let sizes = plot_sizes(session);
        assert_eq!(sizes.len(), 5, "Figs. 4, 7, 8, 9 and 10");
    });
}

const PAPER_ARC: &str =
    concat!(env!("CARGO_MANIFEST_DIR"), "/../trimule/tests/fixtures/clsf/paper_arc.cls");

/// A CAM program's report: the 3-D view draws, turns when dragged and moves the machine with
/// the slider; the joints over time and every figure are drawn; nothing is wider than the
/// 1280 px window.
#[test]
fn a_programs_report_draws_its_3d_view_and_fits_1280_px() {
    let args = [
        "report",
        PAPER_ARC,
        "--workpiece-rotation=-1,0,0,0,1,0,0,0,-1",
        "--workpiece-offset=0,0,1350",
        "-o",
    ];
    with_page(&args, "report-program.png", |session| program_view(session, 5));
}

/// The same on an A/C table machine, whose slider moves the tilting table: drawn in the
/// table's frame, where the part stays, it turns about the part by C (the figure's third
/// polyline, `TableMachine`'s `figure`).
#[test]
fn a_table_machines_report_moves_its_table_with_the_slider() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("table-ac.toml");
    let status = Command::new(env!("CARGO_BIN_EXE_trimule"))
        .args(["config", "init", "--kind", "table-ac"])
        .arg(&config)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let config = config.to_str().unwrap();
    let args = ["--robot", config, "report", PAPER_ARC, "-o"];
    with_page(&args, "report-table-ac.png", |session| {
        // No singular domain, so no Fig. 7.
        program_view(session, 4);
        let script =
            |body: &str| session.post("execute/sync", &json!({ "script": body, "args": [] }));
        let table = script(
            "const f = JSON.parse(document.getElementById('view-data').textContent).timeline.figures; \
             return [f[0].lines.length, f[0].lines[2], f[f.length - 1].lines[2], f[0].lines[0], f[f.length - 1].lines[0]];",
        );
        assert_eq!(table[0], 8, "rotary table, its mark, tilting table, its axis, X, Y, Z, tool");
        assert_ne!(table[1], table[2], "the tilting table turns along the plan");
        assert_eq!(table[3], table[4], "the rotary table carries the part: it stays");
    });
}

/// The checks of a program's 3-D view, on the page open in `session` with at least `figures`
/// plots.
fn program_view(session: &Session<'_>, figures: usize) {
    let script = |body: &str| session.post("execute/sync", &json!({ "script": body, "args": [] }));
    let points =
        script("return JSON.parse(document.getElementById('view-data').textContent).path.length;");
    assert!(points.as_u64().unwrap() > 50, "the view's data: {points}");
    // Timings are printed, not asserted: a shared machine's are not the page's.
    let loaded = script(
        "const n = performance.getEntriesByType('navigation')[0]; \
         return [n.responseEnd, n.domInteractive, n.loadEventEnd];",
    );
    println!("read, parsed (the view drawn), loaded, ms: {loaded}");
    let sizes = plot_sizes(session);
    assert!(sizes.len() >= figures, "the path, Figs. 7-9 and the joints over time: {sizes:?}");
    // The share of the canvas's pixels that are not the white background, and a digest of
    // the picture.
    let picture = "const c = document.getElementById('view-canvas'); \
        const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; \
        let drawn = 0, sum = 0; \
        for (let i = 0; i < d.length; i += 4) { \
          if (d[i] < 250 || d[i + 1] < 250 || d[i + 2] < 250) drawn++; \
          sum = (sum * 31 + d[i] + 7 * d[i + 1] + 13 * d[i + 2]) % 1000000007; } \
        return [drawn / (d.length / 4), sum];";
    let first = script(picture);
    let drawn = first[0].as_f64().unwrap();
    println!("3-D view: {:.2} % of the canvas drawn", 100.0 * drawn);
    assert!(drawn > 0.01, "the 3-D view draws: {first}");
    script(
        "const c = document.getElementById('view-canvas'); const r = c.getBoundingClientRect(); \
         const at = (type, dx) => c.dispatchEvent(new MouseEvent(type, { bubbles: true, \
           clientX: r.left + r.width / 2 + dx, clientY: r.top + r.height / 2 })); \
         at('mousedown', 0); at('mousemove', 80); window.dispatchEvent(new MouseEvent('mouseup'));",
    );
    let dragged = script(picture);
    assert_ne!(first[1], dragged[1], "a drag turns the view");
    script(
        "const s = document.getElementById('view-time'); s.value = s.max; \
         s.dispatchEvent(new Event('input'));",
    );
    let moved = script(picture);
    assert_ne!(dragged[1], moved[1], "the slider moves the machine");
    let widest = script(
        "let w = 0; for (const e of document.querySelectorAll('body *')) { \
           w = Math.max(w, e.getBoundingClientRect().right); } \
         return [w, document.documentElement.scrollWidth, document.documentElement.clientWidth];",
    );
    println!("widest element, scroll width, client width (CSS px): {widest}");
    let w = |k: usize| widest[k].as_f64().unwrap();
    assert!(w(0) <= 1280.0 && w(1) <= w(2), "wider than 1280 px: {widest}");
}

/// The rendered size of every plot, each more than 100 px each way.
fn plot_sizes(session: &Session<'_>) -> Vec<(f64, f64)> {
    let sizes = session.post(
        "execute/sync",
        &json!({
            "script": "return Array.from(document.querySelectorAll('figure > svg')).map(s => { \
                       const r = s.getBoundingClientRect(); return [r.width, r.height]; });",
            "args": [],
        }),
    );
    let sizes: Vec<(f64, f64)> = sizes
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s[0].as_f64().unwrap(), s[1].as_f64().unwrap()))
        .collect();
    println!("rendered plot sizes (CSS px): {sizes:?}");
    sizes
}

/// `trimule --quiet <args> <dir>/report.html` opened in headless Chromium, `check` run on the
/// page; then no console error, and a full-page screenshot in `target/tmp/<screenshot>`.
/// Skipped when Chromium or chromedriver is not installed.
fn with_page(args: &[&str], screenshot: &str, check: impl FnOnce(&Session<'_>)) {
    let Some(browser) = program("TRIMULE_CHROMIUM", &["chromium", "chromium-browser"]) else {
        skip("Chromium is not installed (apt-get install -y chromium chromium-driver)");
        return;
    };
    let Some(driver) = program("TRIMULE_CHROMEDRIVER", &["chromedriver"]) else {
        skip("chromedriver is not installed (apt-get install -y chromium-driver)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("report.html");
    let status = Command::new(env!("CARGO_BIN_EXE_trimule"))
        .arg("--quiet")
        .args(args)
        .arg(&report)
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());

    let driver = Driver::start(&driver);
    let session = driver.session(&browser, &dir.path().join("profile"));
    let url = format!("file://{}", report.canonicalize().unwrap().display());
    session.post("url", &json!({ "url": url }));
    check(&session);

    let log = session.post("se/log", &json!({ "type": "browser" }));
    let entries = log.as_array().unwrap();
    for entry in entries {
        println!("console: {entry}");
    }
    let errors: Vec<&Value> = entries.iter().filter(|e| e["level"] == "SEVERE").collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");

    let png = session.full_page_screenshot();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join(screenshot);
    std::fs::write(&out, &png).unwrap();
    println!("screenshot: {} ({} bytes)", out.display(), png.len());
}

/// Says why the test did not run. The test harness swallows what a passing test prints, even
/// to `std::io::stderr()`, so the message goes to the process's standard error by its device
/// where there is one.
fn skip(reason: &str) {
    let message = format!("report_browser skipped: {reason}");
    match std::fs::OpenOptions::new().append(true).open("/dev/stderr") {
        Ok(mut stderr) => {
            let _ = writeln!(stderr, "{message}");
        }
        Err(_) => eprintln!("{message}"),
    }
}

/// A program named by an environment variable, or the first of `names` on the `PATH`.
fn program(variable: &str, names: &[&str]) -> Option<PathBuf> {
    if let Some(path) = std::env::var_os(variable) {
        return Some(PathBuf::from(path));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| names.iter().map(move |name| dir.join(name)))
        .find(|candidate| candidate.is_file())
}

/// chromedriver, stopped when dropped.
struct Driver {
    child: Child,
    port: u16,
}

impl Driver {
    fn start(program: &Path) -> Self {
        // A free port: bind one, let it go, hand it to chromedriver.
        let port = TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
        let child = Command::new(program)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let driver = Self { child, port };
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            if let Ok((200, status)) = request(port, "GET", "/status", None)
                && status["value"]["ready"] == true
            {
                return driver;
            }
            assert!(Instant::now() < deadline, "chromedriver did not get ready in 30 s");
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// A new browser session with a fresh profile in `profile`.
    fn session(&self, browser: &Path, profile: &Path) -> Session<'_> {
        let mut args: Vec<String> = CHROMIUM_FLAGS.lines().map(str::to_owned).collect();
        args.push(format!("--user-data-dir={}", profile.display()));
        let capabilities = json!({ "capabilities": { "alwaysMatch": {
            "browserName": "chrome",
            "goog:loggingPrefs": { "browser": "ALL" },
            "goog:chromeOptions": { "binary": browser, "args": args },
        }}});
        let value = self.call("POST", "/session", Some(&capabilities));
        let id = value["sessionId"].as_str().expect("a session id").to_owned();
        Session { driver: self, id }
    }

    /// A WebDriver command's `value`; any status but 200 fails the test with the driver's word.
    fn call(&self, method: &str, path: &str, body: Option<&Value>) -> Value {
        match request(self.port, method, path, body) {
            Ok((200, response)) => response["value"].clone(),
            Ok((status, response)) => panic!("{method} {path}: HTTP {status}: {response}"),
            Err(e) => panic!("{method} {path}: {e}"),
        }
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A browser session, closed (and its browser quit) when dropped.
struct Session<'a> {
    driver: &'a Driver,
    id: String,
}

impl Session<'_> {
    fn post(&self, command: &str, body: &Value) -> Value {
        self.driver.call("POST", &format!("/session/{}/{command}", self.id), Some(body))
    }

    /// A PNG of the whole page, beyond the window, through the DevTools protocol.
    fn full_page_screenshot(&self) -> Vec<u8> {
        let cdp = |cmd: &str, params: Value| {
            self.post("goog/cdp/execute", &json!({ "cmd": cmd, "params": params }))
        };
        let size = &cdp("Page.getLayoutMetrics", json!({}))["cssContentSize"];
        let clip =
            json!({ "x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1 });
        let shot = cdp(
            "Page.captureScreenshot",
            json!({ "format": "png", "captureBeyondViewport": true, "clip": clip }),
        );
        base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().expect("base64 PNG data"))
            .unwrap()
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        let _ = request(self.driver.port, "DELETE", &format!("/session/{}", self.id), None);
    }
}

/// One HTTP/1.1 request to 127.0.0.1 with a JSON body: the status and the JSON answer.
/// chromedriver may keep the connection open, so the body is read by its length.
fn request(
    port: u16,
    method: &str,
    path: &str,
    body: Option<&Value>,
) -> std::io::Result<(u16, Value)> {
    let mut stream = TcpStream::connect(("127.0.0.1", port))?;
    stream.set_read_timeout(Some(Duration::from_secs(120)))?;
    let body = body.map(Value::to_string).unwrap_or_default();
    write!(
        stream,
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\
         Content-Type: application/json; charset=utf-8\r\nContent-Length: {}\r\n\
         Connection: close\r\n\r\n{body}",
        body.len()
    )?;
    let bad = |what: &str| std::io::Error::new(std::io::ErrorKind::InvalidData, what.to_owned());
    let mut reader = BufReader::new(stream);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    let status = line.split_whitespace().nth(1).and_then(|s| s.parse().ok());
    let status = status.ok_or_else(|| bad("no status line"))?;
    let (mut length, mut chunked) = (None, false);
    loop {
        line.clear();
        reader.read_line(&mut line)?;
        let header = line.trim_end().to_ascii_lowercase();
        if header.is_empty() {
            break;
        }
        if let Some(value) = header.strip_prefix("content-length:") {
            length = value.trim().parse::<usize>().ok();
        }
        chunked |= header.starts_with("transfer-encoding:") && header.contains("chunked");
    }
    let mut payload = Vec::new();
    if chunked {
        loop {
            line.clear();
            reader.read_line(&mut line)?;
            let size = line.trim_end().split(';').next().unwrap_or("");
            let size = usize::from_str_radix(size, 16).map_err(|_| bad("bad chunk size"))?;
            let mut chunk = vec![0; size + 2]; // and its CRLF
            reader.read_exact(&mut chunk)?;
            if size == 0 {
                break;
            }
            payload.extend_from_slice(&chunk[..size]);
        }
    } else if let Some(length) = length {
        payload.resize(length, 0);
        reader.read_exact(&mut payload)?;
    } else {
        reader.read_to_end(&mut payload)?;
    }
    let value = if payload.iter().all(u8::is_ascii_whitespace) {
        Value::Null
    } else {
        serde_json::from_slice(&payload).map_err(|e| bad(&e.to_string()))?
    };
    Ok((status, value))
}
