//! The little of HTTP/1.1 the page needs, by hand on `std::net`.
//!
//! Why not a crate (`tiny_http`, `hyper`): the server answers one page and a handful of
//! JSON calls from one browser on the loopback interface. What matters is that every
//! request is bounded and checked before anything is done with it, and that is easiest
//! to see (and test) when the whole parser is these hundred lines: a request line, headers
//! up to [`MAX_HEAD`] bytes, a body of at most [`MAX_BODY`] bytes announced by
//! `Content-Length` (no chunked bodies, no keep-alive, no upgrades). Anything else is
//! answered with a 4xx and the connection closed; nothing here panics on input.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::time::Duration;

/// The most bytes of request line and headers read.
pub const MAX_HEAD: usize = 8 * 1024;
/// The largest request body accepted (a simulation request is a few hundred bytes).
pub const MAX_BODY: usize = 64 * 1024;
/// How long a client may take to send its request.
pub const READ_TIMEOUT: Duration = Duration::from_secs(5);

/// A parsed request.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    /// `GET` or `POST` (others are refused before this is built).
    pub method: String,
    /// The path, without the query.
    pub path: String,
    /// The query's `name=value` pairs, percent-decoded.
    pub query: Vec<(String, String)>,
    /// Header names (lower case) and values.
    pub headers: Vec<(String, String)>,
    /// The body.
    pub body: Vec<u8>,
}

impl Request {
    /// A header's value by lower-case name.
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// A query parameter's value.
    pub fn param(&self, name: &str) -> Option<&str> {
        self.query
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A response: status, content type, extra headers and body.
#[derive(Debug, Clone)]
pub struct Response {
    /// Status code.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: &'static str,
    /// Further headers.
    pub headers: Vec<(&'static str, String)>,
    /// Body.
    pub body: Vec<u8>,
}

impl Response {
    /// A JSON response.
    pub fn json(status: u16, v: &serde_json::Value) -> Response {
        Response {
            status,
            content_type: "application/json",
            headers: Vec::new(),
            body: v.to_string().into_bytes(),
        }
    }

    /// A plain-text response (errors).
    pub fn text(status: u16, msg: impl Into<String>) -> Response {
        let mut body = msg.into();
        body.push('\n');
        Response {
            status,
            content_type: "text/plain; charset=utf-8",
            headers: Vec::new(),
            body: body.into_bytes(),
        }
    }

    /// A body of the given type.
    pub fn of(content_type: &'static str, body: impl Into<Vec<u8>>) -> Response {
        Response {
            status: 200,
            content_type,
            headers: Vec::new(),
            body: body.into(),
        }
    }

    /// Adds a header.
    pub fn with_header(mut self, name: &'static str, value: impl Into<String>) -> Response {
        self.headers.push((name, value.into()));
        self
    }

    /// Writes the response and closes (`Connection: close`).
    pub fn write_to(&self, out: &mut impl Write) -> std::io::Result<()> {
        let mut head = format!(
            "HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nConnection: close\r\n\
             Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\n\
             Referrer-Policy: no-referrer\r\nX-Frame-Options: DENY\r\n",
            self.status,
            reason(self.status),
            self.content_type,
            self.body.len()
        );
        for (n, v) in &self.headers {
            head.push_str(&format!("{n}: {v}\r\n"));
        }
        head.push_str("\r\n");
        out.write_all(head.as_bytes())?;
        out.write_all(&self.body)?;
        out.flush()
    }
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        409 => "Conflict",
        411 => "Length Required",
        413 => "Payload Too Large",
        421 => "Misdirected Request",
        422 => "Unprocessable Entity",
        429 => "Too Many Requests",
        431 => "Request Header Fields Too Large",
        500 => "Internal Server Error",
        501 => "Not Implemented",
        503 => "Service Unavailable",
        _ => "",
    }
}

/// Why a request could not be read: the status to answer and a message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refused(pub u16, pub String);

fn refuse<T>(status: u16, msg: &str) -> Result<T, Refused> {
    Err(Refused(status, msg.to_string()))
}

/// Reads one request from `stream`, bounded by [`MAX_HEAD`], [`MAX_BODY`] and
/// [`READ_TIMEOUT`].
pub fn read_request(stream: &TcpStream) -> Result<Request, Refused> {
    let _ = stream.set_read_timeout(Some(READ_TIMEOUT));
    let mut reader = BufReader::new(stream.take((MAX_HEAD + MAX_BODY + 1) as u64));
    let mut head = Vec::new();
    // Read header lines until the blank line, never more than MAX_HEAD bytes.
    loop {
        let mut line = Vec::new();
        let budget = (MAX_HEAD + 1).saturating_sub(head.len()) as u64;
        let n = (&mut reader)
            .take(budget)
            .read_until(b'\n', &mut line)
            .map_err(|_| Refused(400, "the request could not be read".into()))?;
        if n == 0 {
            return refuse(400, "the request ended before its headers did");
        }
        head.extend_from_slice(&line);
        if head.len() > MAX_HEAD {
            return refuse(431, "the request's headers are too long");
        }
        if line == b"\r\n" || line == b"\n" {
            break;
        }
        if !line.ends_with(b"\n") {
            return refuse(400, "the request ended before its headers did");
        }
    }
    let mut req = parse_head(&head)?;
    if req.header("transfer-encoding").is_some() {
        return refuse(411, "send the body with a Content-Length");
    }
    let len = match req.header("content-length") {
        None => 0,
        Some(v) => match v.trim().parse::<usize>() {
            Ok(n) => n,
            Err(_) => return refuse(400, "Content-Length is not a number"),
        },
    };
    if len > MAX_BODY {
        return refuse(413, "the request body is too large");
    }
    if req.method == "POST" && req.header("content-length").is_none() {
        return refuse(411, "a POST needs a Content-Length");
    }
    let mut body = vec![0; len];
    reader
        .read_exact(&mut body)
        .map_err(|_| Refused(400, "the body is shorter than its Content-Length".into()))?;
    req.body = body;
    Ok(req)
}

/// Parses the request line and headers.
pub fn parse_head(head: &[u8]) -> Result<Request, Refused> {
    let text = match std::str::from_utf8(head) {
        Ok(t) => t,
        Err(_) => return refuse(400, "the request's headers are not UTF-8"),
    };
    let mut lines = text.split("\r\n").flat_map(|l| l.split('\n'));
    let first = lines.next().unwrap_or("");
    let mut parts = first.split(' ');
    let (Some(method), Some(target), Some(version), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return refuse(400, "malformed request line");
    };
    if version != "HTTP/1.1" && version != "HTTP/1.0" {
        return refuse(400, "not an HTTP/1.x request");
    }
    if method != "GET" && method != "POST" {
        return refuse(405, "only GET and POST");
    }
    if !target.starts_with('/') {
        return refuse(400, "the request target must be a path");
    }
    let (path, query) = target.split_once('?').unwrap_or((target, ""));
    let query = query
        .split('&')
        .filter(|s| !s.is_empty())
        .map(|kv| {
            let (k, v) = kv.split_once('=').unwrap_or((kv, ""));
            Ok((decode(k)?, decode(v)?))
        })
        .collect::<Result<Vec<_>, Refused>>()?;
    let mut headers = Vec::new();
    for line in lines {
        if line.is_empty() {
            continue;
        }
        let Some((n, v)) = line.split_once(':') else {
            return refuse(400, "malformed header line");
        };
        if n.is_empty() || n.contains(char::is_whitespace) {
            return refuse(400, "malformed header name");
        }
        headers.push((n.to_ascii_lowercase(), v.trim().to_string()));
        if headers.len() > 100 {
            return refuse(431, "too many headers");
        }
    }
    Ok(Request {
        method: method.to_string(),
        path: decode(path)?,
        query,
        headers,
        body: Vec::new(),
    })
}

/// Percent-decoding (and `+` as space) of a URL component.
pub fn decode(s: &str) -> Result<String, Refused> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                let hex = b
                    .get(i + 1..i + 3)
                    .and_then(|h| std::str::from_utf8(h).ok())
                    .and_then(|h| u8::from_str_radix(h, 16).ok());
                match hex {
                    Some(v) => out.push(v),
                    None => return refuse(400, "malformed percent-encoding"),
                }
                i += 3;
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            c => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).map_err(|_| Refused(400, "the URL is not UTF-8".into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heads_parse_and_bad_ones_are_refused() {
        let r =
            parse_head(b"GET /api/x?token=a%20b&n HTTP/1.1\r\nHost: localhost:1\r\n\r\n").unwrap();
        assert_eq!(r.path, "/api/x");
        assert_eq!(r.param("token"), Some("a b"));
        assert_eq!(r.header("host"), Some("localhost:1"));
        for bad in [
            &b"GET\r\n\r\n"[..],
            b"DELETE / HTTP/1.1\r\n\r\n",
            b"GET / HTTP/2\r\n\r\n",
            b"GET http://x/ HTTP/1.1\r\n\r\n",
            b"GET /%zz HTTP/1.1\r\n\r\n",
            b"GET / HTTP/1.1\r\nno colon\r\n\r\n",
            b"GET / HTTP/1.1\r\n\xff: x\r\n\r\n",
        ] {
            assert!(
                parse_head(bad).is_err(),
                "{:?}",
                String::from_utf8_lossy(bad)
            );
        }
    }
}
