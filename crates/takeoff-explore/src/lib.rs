//! `takeoff explore`: a local web page on which to adjust a take-off model by hand over a
//! measured record, live.
//!
//! [`Server::bind`] opens a listener on 127.0.0.1 (a free port unless one is asked for)
//! and draws a random token; [`Server::url`] is the address to open; [`Server::run`]
//! answers requests until the process ends. The page (HTML, JavaScript and CSS embedded
//! in the binary, no CDN) calls a small JSON API ([`api`]) that simulates the model with
//! the slider values, fits from them (Levenberg–Marquardt, `takeoff_fit::refine_from`),
//! diagnoses, maps x_JUMP over angle of attack × stiffness and writes documents.
//!
//! Safety: every request must carry the token (`?token=` or the `X-Token` header) and a
//! `Host` header of `127.0.0.1:PORT` or `localhost:PORT` (a page of another site that
//! rebinds a name to 127.0.0.1 sends its own host name); requests are bounded
//! ([`http::MAX_HEAD`], [`http::MAX_BODY`], [`http::READ_TIMEOUT`]); a malformed one gets
//! a 4xx; at most [`MAX_CONNECTIONS`] are served at once; and a client's simulations are
//! coalesced: while one runs, only the newest waiting request is kept, the others are
//! answered 409 without simulating.

pub mod api;
pub mod http;

use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

pub use api::{Session, Start};

/// The most connections served at once; more get a 503.
pub const MAX_CONNECTIONS: usize = 32;

/// The page, its script and its style, embedded.
const INDEX_HTML: &str = include_str!("page/index.html");
const APP_JS: &str = include_str!("page/app.js");
const APP_CSS: &str = include_str!("page/app.css");

/// A bound server.
pub struct Server {
    listener: TcpListener,
    port: u16,
    token: String,
    session: Arc<Session>,
}

impl Server {
    /// Binds 127.0.0.1:`port` (0: a free port) for `session`.
    pub fn bind(session: Session, port: u16) -> anyhow::Result<Server> {
        let listener = TcpListener::bind(("127.0.0.1", port)).map_err(|e| {
            anyhow::anyhow!("cannot listen on 127.0.0.1:{port}: {e} (give another --port, or none for a free one)")
        })?;
        let port = listener.local_addr()?.port();
        Ok(Server {
            listener,
            port,
            token: new_token(),
            session: Arc::new(session),
        })
    }

    /// The port listened on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// The token every request must carry.
    pub fn token(&self) -> &str {
        &self.token
    }

    /// The page's address, token included.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}/?token={}", self.port, self.token)
    }

    /// Serves until the process ends (each connection on its own thread).
    pub fn run(self) -> anyhow::Result<()> {
        let shared = Arc::new(Shared {
            port: self.port,
            token: self.token,
            session: self.session,
            active: AtomicUsize::new(0),
        });
        for stream in self.listener.incoming() {
            let Ok(stream) = stream else { continue };
            if shared.active.fetch_add(1, Ordering::SeqCst) >= MAX_CONNECTIONS {
                shared.active.fetch_sub(1, Ordering::SeqCst);
                let _ = http::Response::text(503, "too many connections").write_to(&mut &stream);
                continue;
            }
            let shared = Arc::clone(&shared);
            let spawned = std::thread::Builder::new()
                .name("explore-conn".into())
                .spawn(move || {
                    serve_connection(&shared, &stream);
                    shared.active.fetch_sub(1, Ordering::SeqCst);
                });
            if spawned.is_err() {
                // The closure (and its count) is gone with the failed spawn.
                continue;
            }
        }
        Ok(())
    }
}

struct Shared {
    port: u16,
    token: String,
    session: Arc<Session>,
    active: AtomicUsize,
}

/// 32 random hex digits (128 bits).
fn new_token() -> String {
    use rand::Rng;
    let v: u128 = rand::rng().random();
    format!("{v:032x}")
}

/// Equality that takes as long whatever the first differing byte.
fn same(a: &str, b: &str) -> bool {
    a.len() == b.len()
        && a.bytes()
            .zip(b.bytes())
            .fold(0u8, |acc, (x, y)| acc | (x ^ y))
            == 0
}

fn serve_connection(shared: &Shared, stream: &TcpStream) {
    let _ = stream.set_nodelay(true);
    let response = match http::read_request(stream) {
        Ok(req) => {
            let work = std::panic::AssertUnwindSafe(|| respond(shared, &req));
            std::panic::catch_unwind(work)
                .unwrap_or_else(|_| http::Response::text(500, "internal error"))
        }
        Err(http::Refused(status, msg)) => http::Response::text(status, msg),
    };
    let mut out = stream;
    let _ = response.write_to(&mut out);
    let _ = stream.shutdown(std::net::Shutdown::Write);
}

/// Checks the host and the token, then routes.
fn respond(shared: &Shared, req: &http::Request) -> http::Response {
    let host_ok = req.header("host").is_some_and(|h| {
        h == format!("127.0.0.1:{}", shared.port) || h == format!("localhost:{}", shared.port)
    });
    if !host_ok {
        return http::Response::text(
            421,
            "this server answers only requests for 127.0.0.1 or localhost on its own port",
        );
    }
    let token = req.param("token").or_else(|| req.header("x-token"));
    if !token.is_some_and(|t| same(t, &shared.token)) {
        return http::Response::text(
            403,
            "a token is required: open the address `takeoff explore` printed",
        );
    }
    match (req.method.as_str(), req.path.as_str()) {
        ("GET", "/") => http::Response::of(
            "text/html; charset=utf-8",
            INDEX_HTML.replace("__TOKEN__", &shared.token),
        )
        .with_header(
            "Content-Security-Policy",
            "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; \
             connect-src 'self'; frame-ancestors 'none'",
        ),
        ("GET", "/app.js") => http::Response::of("text/javascript; charset=utf-8", APP_JS),
        ("GET", "/app.css") => http::Response::of("text/css; charset=utf-8", APP_CSS),
        (_, p) if p.starts_with("/api/") => shared.session.handle(req),
        ("POST", "/") | ("POST", "/app.js") | ("POST", "/app.css") => {
            http::Response::text(405, "use GET")
        }
        _ => http::Response::text(404, "not found"),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tokens_are_long_and_differ() {
        let (a, b) = (super::new_token(), super::new_token());
        assert_eq!(a.len(), 32);
        assert_ne!(a, b);
        assert!(super::same(&a, &a.clone()));
        assert!(!super::same(&a, &b));
        assert!(!super::same(&a, "short"));
    }
}
