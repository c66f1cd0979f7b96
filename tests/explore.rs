//! `takeoff explore`: the server's refusals (without a browser), and the page in a real
//! headless browser (Debian's chromium driven by chromedriver over the WebDriver HTTP
//! protocol; skipped, with a message, when either is missing).

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A running `takeoff explore`, killed when dropped.
struct Explore {
    child: Child,
    url: String,
    port: u16,
    token: String,
}

impl Explore {
    fn start(args: &[&str]) -> Explore {
        let mut child = Command::new(env!("CARGO_BIN_EXE_takeoff"))
            .arg("explore")
            .args(args)
            .current_dir(root())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start takeoff explore");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("stdout"))
            .read_line(&mut line)
            .expect("the address");
        let url = line.trim().to_string();
        let rest = url
            .strip_prefix("http://127.0.0.1:")
            .unwrap_or_else(|| panic!("address on 127.0.0.1: {url}"));
        let (port, token) = rest.split_once("/?token=").expect("a token in the address");
        Explore {
            port: port.parse().expect("a port"),
            token: token.to_string(),
            url: url.clone(),
            child,
        }
    }

    /// Sends raw bytes, returns the status code (0 when the server sent nothing) and body.
    fn raw(&self, bytes: &[u8]) -> (u16, String) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).expect("connect");
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let _ = s.write_all(bytes);
        let _ = s.shutdown(std::net::Shutdown::Write);
        let mut out = Vec::new();
        let _ = s.read_to_end(&mut out);
        let text = String::from_utf8_lossy(&out).to_string();
        let status = text
            .split(' ')
            .nth(1)
            .and_then(|c| c.parse().ok())
            .unwrap_or(0);
        let body = text
            .split_once("\r\n\r\n")
            .map(|(_, b)| b.to_string())
            .unwrap_or_default();
        (status, body)
    }

    fn request(&self, method: &str, target: &str, host: &str, body: &str) -> (u16, String) {
        let req = format!(
            "{method} {target} HTTP/1.1\r\nHost: {host}\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        );
        self.raw(req.as_bytes())
    }

    fn host(&self) -> String {
        format!("127.0.0.1:{}", self.port)
    }

    fn get(&self, path: &str) -> (u16, String) {
        let sep = if path.contains('?') { '&' } else { '?' };
        let t = format!("{path}{sep}token={}", self.token);
        self.request("GET", &t, &self.host(), "")
    }

    fn post(&self, path: &str, body: &str) -> (u16, String) {
        let t = format!("{path}?token={}", self.token);
        self.request("POST", &t, &self.host(), body)
    }
}

impl Drop for Explore {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn requests_without_the_token_are_refused() {
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    let host = ex.host();
    assert_eq!(ex.request("GET", "/", &host, "").0, 403);
    assert_eq!(ex.request("GET", "/api/init", &host, "").0, 403);
    assert_eq!(ex.request("GET", "/app.js", &host, "").0, 403);
    assert_eq!(ex.request("GET", "/?token=0123", &host, "").0, 403);
    let wrong = format!("/?token={}", "0".repeat(ex.token.len()));
    assert_eq!(ex.request("GET", &wrong, &host, "").0, 403);
    // In a header instead of the query: accepted.
    let req = format!(
        "GET /api/init HTTP/1.1\r\nHost: {host}\r\nX-Token: {}\r\n\r\n",
        ex.token
    );
    assert_eq!(ex.raw(req.as_bytes()).0, 200);
    let (status, page) = ex.get("/");
    assert_eq!(status, 200);
    assert!(page.contains("takeoff explore") && page.contains(&ex.token));
    assert!(ex.url.ends_with(&ex.token));
}

#[test]
fn other_hosts_are_refused() {
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    let t = format!("/api/init?token={}", ex.token);
    let port = ex.port;
    for host in [
        "evil.example".to_string(),
        format!("evil.example:{port}"),
        format!("127.0.0.2:{port}"),
        format!("127.0.0.1:{}", port.wrapping_add(1)),
        format!("localhost.evil.example:{port}"),
        String::new(),
    ] {
        let (status, _) = ex.request("GET", &t, &host, "");
        assert!((400..500).contains(&status), "Host {host:?}: {status}");
    }
    let no_host = format!("GET {t} HTTP/1.1\r\n\r\n");
    assert_eq!(ex.raw(no_host.as_bytes()).0, 421);
    assert_eq!(
        ex.request("GET", &t, &format!("localhost:{port}"), "").0,
        200
    );
    assert_eq!(ex.request("GET", &t, &ex.host(), "").0, 200);
}

#[test]
fn malformed_and_oversized_requests_get_a_4xx_and_the_server_keeps_running() {
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    let host = ex.host();
    let tok = &ex.token;
    let huge_header = format!(
        "GET /?token={tok} HTTP/1.1\r\nHost: {host}\r\nX-Pad: {}\r\n\r\n",
        "a".repeat(20_000)
    );
    let huge_body = format!(
        "POST /api/simulate?token={tok} HTTP/1.1\r\nHost: {host}\r\nContent-Length: 10000000\r\n\r\n{{}}"
    );
    let cases: Vec<Vec<u8>> = vec![
        b"GARBAGE\r\n\r\n".to_vec(),
        b"\r\n\r\n".to_vec(),
        b"GET / HTTP/1.1\r\nHost".to_vec(),
        b"\xff\xfe\r\n\r\n".to_vec(),
        format!("DELETE /?token={tok} HTTP/1.1\r\nHost: {host}\r\n\r\n").into_bytes(),
        format!("GET /%zz?token={tok} HTTP/1.1\r\nHost: {host}\r\n\r\n").into_bytes(),
        huge_header.into_bytes(),
        huge_body.into_bytes(),
        format!("POST /api/simulate?token={tok} HTTP/1.1\r\nHost: {host}\r\nContent-Length: x\r\n\r\n").into_bytes(),
        format!("POST /api/simulate?token={tok} HTTP/1.1\r\nHost: {host}\r\n\r\n{{}}").into_bytes(),
        format!("POST /api/simulate?token={tok} HTTP/1.1\r\nHost: {host}\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n").into_bytes(),
        format!("POST /api/simulate?token={tok} HTTP/1.1\r\nHost: {host}\r\nContent-Length: 50\r\n\r\n{{}}").into_bytes(),
    ];
    for (i, c) in cases.iter().enumerate() {
        let (status, _) = ex.raw(c);
        assert!((400..500).contains(&status), "case {i}: {status}");
    }
    for (path, body) in [
        ("/api/simulate", "not json"),
        ("/api/simulate", r#"{"effects": "leg-spring"}"#),
        ("/api/simulate", r#"{"effects": ["no-such-effect"]}"#),
        ("/api/simulate", r#"{"params": {"k": "soft"}}"#),
        ("/api/simulate", r#"{"params": [1, 2]}"#),
        (
            "/api/map",
            r#"{"effects": ["leg-spring", "leg-spring", 3]}"#,
        ),
        ("/api/fit", "{"),
        ("/api/nothing", "{}"),
        ("/api/init", "{}"),
    ] {
        let (status, body_out) = ex.post(path, body);
        assert!(
            (400..500).contains(&status),
            "{path} {body}: {status} {body_out}"
        );
    }
    assert_eq!(ex.get("/api/job").0, 400);
    assert_eq!(ex.get("/api/job?id=99").0, 404);
    assert_eq!(ex.get("/api/job?id=x").0, 400);
    assert_eq!(ex.get("/nothing").0, 404);
    // Values beyond the bounds are clamped to them, not simulated out of range.
    let (status, out) = ex.post("/api/simulate", r#"{"params": {"k": 1e300}}"#);
    assert_eq!(status, 200, "{out}");
    // Still serving.
    let (status, init) = ex.get("/api/init");
    assert_eq!(status, 200);
    let init: Value = serde_json::from_str(&init).unwrap();
    assert!(init["times"].as_array().unwrap().len() > 100);
}

#[test]
fn a_simulation_answers_the_curves_the_summary_and_the_sliders() {
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    let (status, out) = ex.post("/api/simulate", "{}");
    assert_eq!(status, 200, "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["model"], "two-mass");
    let n = v["fx_model"].as_array().unwrap().len();
    assert!(n > 100);
    assert!(v["rmse_N"].as_f64().unwrap() > 0.0);
    assert!(v["summary"]["x_jump_m"].as_f64().unwrap() > 4.0);
    let k = v["specs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "k")
        .unwrap();
    assert_eq!(k["unit"], "N/m");
    assert_eq!(k["group"], "leg-spring");
    assert!(k["default"].as_f64().unwrap() > 0.0);
    // The curves CSV is `takeoff fit --curves`'s layout.
    let (status, csv) = ex.post("/api/curves.csv", r#"{"params": {"k": 20000}}"#);
    assert_eq!(status, 200);
    assert!(csv.starts_with("rung,model,time_s,trial_time_s,fx_measured_N"));
    assert_eq!(csv.lines().count(), n + 1);
    // The document is `takeoff simulate --json`'s: the same values give the same summary.
    let (status, doc) = ex.post("/api/document", r#"{"effects": ["leg-spring"]}"#);
    assert_eq!(status, 200);
    let doc: Value = serde_json::from_str(&doc).unwrap();
    assert_eq!(doc["model"], "spring-mass");
    assert!(doc["parameters"]["k"]["value"].as_f64().is_some());
}

#[test]
fn fit_from_here_reaches_the_fit_commands_rmse() {
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    let cli = cli_fit_rmse();
    let (status, out) = ex.post("/api/fit", r#"{"params": {"k": 25000}}"#);
    assert_eq!(status, 200, "{out}");
    let id = serde_json::from_str::<Value>(&out).unwrap()["job"]
        .as_u64()
        .unwrap();
    let t0 = Instant::now();
    let outcome = loop {
        let (_, j) = ex.get(&format!("/api/job?id={id}"));
        let j: Value = serde_json::from_str(&j).unwrap();
        if j["done"] == true {
            break j;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the fit takes too long"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    let rmse = outcome["outcome"]["rmse_N"].as_f64().expect("an RMSE");
    assert!((rmse / cli - 1.0).abs() < 0.01, "{rmse} vs {cli}");
    assert_eq!(outcome["outcome"]["document"]["kind"], "fit");
}

/// `takeoff fit fixtures/trials/demo.csv --json`'s `rmse_N`.
fn cli_fit_rmse() -> f64 {
    let out = Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args([
            "fit",
            "fixtures/trials/demo.csv",
            "--json",
            "--bootstrap",
            "0",
        ])
        .current_dir(root())
        .stdin(Stdio::null())
        .output()
        .expect("takeoff fit");
    let v: Value = serde_json::from_slice(&out.stdout).expect("fit --json");
    v["rmse_N"].as_f64().expect("rmse_N")
}

// ---------------------------------------------------------------------------------------
// The browser: chromedriver's WebDriver protocol, by hand over HTTP/JSON.

fn find_program(env: &str, candidates: &[&str]) -> Option<PathBuf> {
    if let Ok(p) = std::env::var(env) {
        return Some(PathBuf::from(p)).filter(|p| p.exists());
    }
    candidates.iter().map(PathBuf::from).find(|p| p.exists())
}

/// One HTTP/1.1 exchange with chromedriver.
fn http_json(port: u16, method: &str, path: &str, body: Option<&Value>) -> Value {
    let body = body.map(|b| b.to_string()).unwrap_or_default();
    let mut s = TcpStream::connect(("127.0.0.1", port)).expect("connect to chromedriver");
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    let req = format!(
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    s.write_all(req.as_bytes()).unwrap();
    // Read the head, then exactly Content-Length bytes (chromedriver may keep the
    // connection open), or chunks, or to the end.
    let mut r = BufReader::new(s);
    let mut head = String::new();
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).unwrap() == 0 || line == "\r\n" {
            break;
        }
        head.push_str(&line);
    }
    let lower = head.to_ascii_lowercase();
    let len = lower
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))
        .and_then(|v| v.trim().parse::<usize>().ok());
    let rest = if let Some(n) = len {
        let mut b = vec![0; n];
        r.read_exact(&mut b).unwrap();
        String::from_utf8_lossy(&b).to_string()
    } else if lower.contains("transfer-encoding: chunked") {
        let mut out = String::new();
        loop {
            let mut size = String::new();
            r.read_line(&mut size).unwrap();
            let n = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
            if n == 0 {
                break;
            }
            let mut b = vec![0; n + 2];
            r.read_exact(&mut b).unwrap();
            out.push_str(&String::from_utf8_lossy(&b[..n]));
        }
        out
    } else {
        let mut b = String::new();
        r.read_to_string(&mut b).unwrap();
        b
    };
    serde_json::from_str(&rest).unwrap_or_else(|e| panic!("{e}: {rest}"))
}

struct Browser {
    driver: Child,
    port: u16,
    session: String,
}

impl Browser {
    /// Starts chromedriver and a headless chromium, or says why not.
    fn start() -> Result<Browser, String> {
        let chromium = find_program(
            "TAKEOFF_CHROMIUM",
            &["/usr/bin/chromium", "/usr/bin/chromium-browser"],
        )
        .ok_or("no chromium (apt-get install chromium, or set TAKEOFF_CHROMIUM)")?;
        let driver = find_program("TAKEOFF_CHROMEDRIVER", &["/usr/bin/chromedriver"]).ok_or(
            "no chromedriver (apt-get install chromium-driver, or set TAKEOFF_CHROMEDRIVER)",
        )?;
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .and_then(|l| l.local_addr())
            .map_err(|e| e.to_string())?
            .port();
        let child = Command::new(&driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .map_err(|e| format!("{}: {e}", driver.display()))?;
        // Owned at once, so that chromedriver is stopped however this ends.
        let mut browser = Browser {
            driver: child,
            port,
            session: String::new(),
        };
        let t0 = Instant::now();
        while TcpStream::connect(("127.0.0.1", port)).is_err() {
            if t0.elapsed() > Duration::from_secs(20) {
                return Err("chromedriver did not start".into());
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let caps = json!({ "capabilities": { "alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium.display().to_string(),
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu",
                         "--disable-dev-shm-usage", "--window-size=1500,1300",
                         "--hide-scrollbars"]
            }
        }}});
        let v = http_json(port, "POST", "/session", Some(&caps));
        let Some(session) = v["value"]["sessionId"].as_str() else {
            return Err(format!("chromedriver gave no session: {v}"));
        };
        browser.session = session.to_string();
        Ok(browser)
    }

    fn cmd(&self, method: &str, what: &str, body: Option<&Value>) -> Value {
        let path = format!("/session/{}/{what}", self.session);
        http_json(self.port, method, &path, body)["value"].clone()
    }

    fn open(&self, url: &str) {
        self.cmd("POST", "url", Some(&json!({ "url": url })));
    }

    fn js(&self, script: &str) -> Value {
        let v = self.cmd(
            "POST",
            "execute/sync",
            Some(&json!({ "script": script, "args": [] })),
        );
        if v.get("error").is_some() {
            panic!("script failed: {v}\n{script}");
        }
        v
    }

    /// Waits until `cond` (a JS expression) is true.
    fn wait(&self, cond: &str, secs: u64) {
        let t0 = Instant::now();
        while self.js(&format!("return !!({cond});")) != json!(true) {
            if t0.elapsed() > Duration::from_secs(secs) {
                self.screenshot(&shots().join("timeout.png"));
                let status = self.js("return document.getElementById('status').textContent;");
                panic!("timed out waiting for {cond}; the page says {status}");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn screenshot(&self, path: &Path) {
        let b64 = self.cmd("GET", "screenshot", None);
        let png = base64_decode(b64.as_str().expect("base64"));
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, png).unwrap();
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if self.session.is_empty() {
            let _ = self.driver.kill();
            let _ = self.driver.wait();
            return;
        }
        let _ = http_json(
            self.port,
            "DELETE",
            &format!("/session/{}", self.session),
            None,
        );
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::new();
    let (mut acc, mut bits) = (0u32, 0);
    for v in s.bytes().filter_map(val) {
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    out
}

/// Where the screenshots go: `target/explore-screenshots/`.
fn shots() -> PathBuf {
    root().join("target").join("explore-screenshots")
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

#[test]
fn the_page_in_a_headless_browser() {
    let browser = match Browser::start() {
        Ok(b) => b,
        Err(why) => {
            // CI installs the browser and sets TAKEOFF_REQUIRE_BROWSER: there
            // a missing browser is a failure, not a skip.
            assert!(
                std::env::var_os("TAKEOFF_REQUIRE_BROWSER").is_none(),
                "TAKEOFF_REQUIRE_BROWSER is set but the browser test cannot run: {why}"
            );
            eprintln!("SKIPPED the browser test: {why}");
            return;
        }
    };
    let ex = Explore::start(&["fixtures/trials/demo.csv"]);
    browser.open(&ex.url);
    // Loads with the demo trial.
    browser.wait("document.body.dataset.ready === '1'", 30);
    browser.wait("document.querySelector('#map rect') !== null", 30);
    let title = browser.js("return document.getElementById('trial').textContent;");
    assert!(title.as_str().unwrap().contains("demo.csv"), "{title}");
    let n_measured = browser.js(
        "return document.getElementById('fy-measured').getAttribute('points').trim().split(' ').length;",
    );
    assert!(n_measured.as_u64().unwrap() > 100);
    let rmse0 = browser.js("return +document.getElementById('rmse').dataset.value;");
    let curve0 = browser.js("return document.getElementById('fy-model').getAttribute('points');");
    browser.screenshot(&shots().join("1-loaded.png"));

    // Moving the k slider moves the model curve and the RMSE.
    browser.js(
        "const s = document.getElementById('slider-k'); s.value = Math.round(s.max * 0.55);
         s.dispatchEvent(new Event('input'));",
    );
    browser.wait(
        &format!("+document.getElementById('rmse').dataset.value !== {rmse0}"),
        10,
    );
    browser.wait("!window.exploreState.inFlight", 10);
    let rmse1 = browser.js("return +document.getElementById('rmse').dataset.value;");
    let curve1 = browser.js("return document.getElementById('fy-model').getAttribute('points');");
    assert_ne!(curve0, curve1, "the curve moved");
    assert_ne!(rmse0, rmse1, "the RMSE changed");
    browser.screenshot(&shots().join("2-k-moved.png"));

    // Latency: one move at a time, then a drag (a move every 16 ms, a frame).
    browser.js("window.exploreStats.latencies = []; window.exploreStats.server_ms = [];");
    for i in 0..40 {
        let u = 0.3 + 0.01 * i as f64;
        browser.js(&format!(
            "const s = document.getElementById('slider-k'); s.value = Math.round(s.max * {u});
             s.dispatchEvent(new Event('input'));"
        ));
        browser.wait(
            "!window.exploreState.inFlight && !window.exploreState.pending",
            10,
        );
    }
    let single: Vec<f64> =
        serde_json::from_value(browser.js("return window.exploreStats.latencies;")).unwrap();
    let server: Vec<f64> =
        serde_json::from_value(browser.js("return window.exploreStats.server_ms;")).unwrap();
    let draw: Vec<f64> =
        serde_json::from_value(browser.js("return window.exploreStats.draw_ms;")).unwrap();
    browser.js("window.exploreStats.latencies = [];");
    browser.js(
        "window.__storm = 0; const s = document.getElementById('slider-k');
         const id = setInterval(() => { s.value = Math.round(s.max * (0.3 + 0.002 * window.__storm));
           s.dispatchEvent(new Event('input')); if (++window.__storm >= 200) clearInterval(id); }, 16);",
    );
    browser.wait(
        "window.__storm >= 200 && !window.exploreState.inFlight && !window.exploreState.pending",
        30,
    );
    let storm: Vec<f64> =
        serde_json::from_value(browser.js("return window.exploreStats.latencies;")).unwrap();
    let (mut s1, mut s2, mut s3) = (single.clone(), storm.clone(), server.clone());
    let max = |v: &[f64]| v.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "latency, one move at a time: n {} median {:.1} ms max {:.1} ms (server {:.2} ms, drawing {:.1} ms median)",
        s1.len(),
        median(&mut s1),
        max(&single),
        median(&mut s3),
        median(&mut draw.clone())
    );
    eprintln!(
        "latency, a drag of 200 moves every 16 ms: {} redraws, median {:.1} ms max {:.1} ms",
        s2.len(),
        median(&mut s2),
        max(&storm)
    );
    // Speed is measured, not asserted (docs/performance.md, issue 19: no test depends on
    // the wall clock): the figures above are printed. TAKEOFF_EXPLORE_LATENCY_MS=50 turns
    // them into a check for a measuring run on a quiet machine: server + drawing per move
    // and the end-to-end median both within that many ms.
    if let Some(limit) = std::env::var("TAKEOFF_EXPLORE_LATENCY_MS")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        let own = median(&mut s3) + median(&mut draw.clone());
        assert!(own < limit, "server + drawing {own} ms");
        assert!(median(&mut s1) < limit, "{single:?}");
    }
    assert!(s2.len() <= 200);

    // Fit from here: the RMSE of `takeoff fit`. "Fit from here" is a local
    // refinement (the global search is `takeoff fit`): from the drag's end, k
    // at its upper bound of 100 kN/m, it ends in a local minimum (119.3 N at
    // k 19.9 kN/m since the ground-force take-off; measured with
    // `takeoff_fit::refine_from`, which reaches 3.93 N from any k of
    // 3–80 kN/m). So the slider goes back into the range first.
    browser.js(
        "const s = document.getElementById('slider-k'); s.value = Math.round(s.max * 0.55);
         s.dispatchEvent(new Event('input'));",
    );
    browser.wait(
        "!window.exploreState.busy && !window.exploreState.inFlight",
        30,
    );
    let cli = cli_fit_rmse();
    browser.js("document.getElementById('fit').click();");
    browser.wait("document.getElementById('fit').dataset.rmse !== undefined && !window.exploreState.busy && !window.exploreState.inFlight", 60);
    let fitted = browser
        .js("return +document.getElementById('rmse').dataset.value;")
        .as_f64()
        .unwrap();
    let job_rmse = browser.js("return +document.getElementById('fit').dataset.rmse;");
    let said = browser.js("return document.getElementById('status').textContent;");
    let k = browser.js("return window.exploreState.params.k;");
    eprintln!("fit from here: RMSE {fitted} N on the page, {job_rmse} N by the job ({said}, k {k}); takeoff fit: {cli} N");
    browser.screenshot(&shots().join("3-fitted.png"));
    assert!((fitted / cli - 1.0).abs() < 0.01, "{fitted} vs {cli}");
    browser.screenshot(&shots().join("3-fitted.png"));

    // The command line the page offers simulates the same take-off.
    let command = browser.js("return document.getElementById('command').value;");
    let words: Vec<&str> = command.as_str().unwrap().split_whitespace().collect();
    assert_eq!(&words[..3], &["takeoff", "simulate", "--effects"]);
    let out = Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args(&words[1..])
        .arg("--json")
        .current_dir(root())
        .output()
        .unwrap();
    let sim: Value = serde_json::from_slice(&out.stdout).expect("simulate --json");
    let page = browser.js("return window.exploreState.sim.summary.x_jump_m;");
    let (a, b) = (sim["x_jump_m"].as_f64().unwrap(), page.as_f64().unwrap());
    assert!(
        (a / b - 1.0).abs() < 1e-4,
        "x_JUMP {a} by the command, {b} on the page"
    );

    // Save: at the fit's optimum, the fit's result document; the curves and the figure.
    browser.js("document.getElementById('save').click();");
    browser.js("document.getElementById('csv').click();");
    browser.js("document.getElementById('svg').click();");
    browser.wait("window.exploreStats.downloads.length === 3", 10);
    let by_name = |n: &str| {
        let saved = browser.js("return window.exploreStats.downloads;");
        let names: Vec<Value> = saved
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d["name"].clone())
            .collect();
        saved
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == n)
            .unwrap_or_else(|| panic!("no {n} in {names:?}"))["text"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let doc: Value = serde_json::from_str(&by_name("fit.json")).unwrap();
    assert_eq!(doc["kind"], "fit");
    assert!((doc["rmse_N"].as_f64().unwrap() / cli - 1.0).abs() < 0.01);
    assert!(by_name("curves.csv").starts_with("rung,model,time_s"));
    let svg = by_name("figure.svg");
    assert!(
        svg.contains("<svg") && svg.contains("id=\"fy-model\""),
        "{}",
        &svg[..200]
    );
    // Moved off the optimum, Save writes the hand-set values as a simulate document.
    browser.js(
        "const s = document.getElementById('slider-eps'); s.value = Math.round(s.max * 0.5);
         s.dispatchEvent(new Event('input'));",
    );
    browser.wait(
        "!window.exploreState.inFlight && !window.exploreState.pending",
        10,
    );
    browser.js("document.getElementById('save').click();");
    browser.wait("window.exploreStats.downloads.length === 4", 10);
    let doc: Value = serde_json::from_str(&by_name("simulate.json")).unwrap();
    assert_eq!(doc["model"], "two-mass");
    assert!(doc["x_jump_m"].as_f64().is_some());

    // Diagnose: the candidates listed.
    browser.js("document.getElementById('diagnose').click();");
    browser.wait(
        "document.querySelectorAll('#candidates li').length > 0 && !window.exploreState.busy",
        90,
    );
    browser.wait("!window.exploreState.inFlight", 10);
    browser.screenshot(&shots().join("4-diagnosed.png"));

    // Switching swing-mass off changes the curve.
    let before = browser.js("return document.getElementById('fy-model').getAttribute('points');");
    browser.js("document.getElementById('effect-swing-mass').click();");
    browser.wait(
        "document.getElementById('model-name').textContent !== 'two-mass' && !window.exploreState.inFlight",
        10,
    );
    let after = browser.js("return document.getElementById('fy-model').getAttribute('points');");
    assert_ne!(before, after, "switching swing-mass off changes the curve");
    let model = browser.js("return document.getElementById('model-name').textContent;");
    assert_eq!(model, "spring-mass-lengthening");
    assert_eq!(
        browser.js("return document.getElementById('slider-lambda');"),
        Value::Null,
        "the swing mass's sliders are gone"
    );
    browser.screenshot(&shots().join("5-swing-mass-off.png"));
}

#[test]
fn a_missing_trial_is_an_error_before_any_server_starts() {
    let out = Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args(["explore", "no/such/trial.csv"])
        .current_dir(root())
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    assert!(String::from_utf8_lossy(&out.stderr).contains("error:"));
}

#[test]
fn from_a_result_starts_at_its_model_and_fitted_values() {
    let dir = tempfile::tempdir().unwrap();
    let fit = dir.path().join("fit.json");
    let st = Command::new(env!("CARGO_BIN_EXE_takeoff"))
        .args([
            "fit",
            "fixtures/trials/demo.csv",
            "--model",
            "spring-mass-lengthening",
        ])
        .args(["--bootstrap", "0", "--out"])
        .arg(&fit)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(st.success());
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&fit).unwrap()).unwrap();
    let ex = Explore::start(&["fixtures/trials/demo.csv", "--from", fit.to_str().unwrap()]);
    let init: Value = serde_json::from_str(&ex.get("/api/init").1).unwrap();
    assert_eq!(
        init["start"]["effects"],
        json!(["leg-spring", "leg-lengthening"])
    );
    let k = init["start"]["params"]["k"].as_f64().unwrap();
    assert_eq!(k, doc["parameters"]["k"]["value"].as_f64().unwrap());
    // The same RMSE as the fit's, simulated again from its values.
    let sim: Value = serde_json::from_str(&ex.post("/api/simulate", "{}").1).unwrap();
    let (a, b) = (
        sim["rmse_N"].as_f64().unwrap(),
        doc["rmse_N"].as_f64().unwrap(),
    );
    assert!((a / b - 1.0).abs() < 1e-6, "{a} vs {b}");
}
