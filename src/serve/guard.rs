//! Which requests the server answers: its own `Host` (a name that
//! resolves elsewhere, DNS rebinding, is refused) and, when there is an
//! `Origin`, its own origin (another site's page is refused).

use std::net::{IpAddr, SocketAddr};

use axum::http::{header, HeaderMap};

/// The hosts and origins a server at one address answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Allowed {
    ip: IpAddr,
    port: u16,
}

impl Allowed {
    /// A server listening at `addr`: `Host` must be `localhost:PORT` (when
    /// it listens on loopback) or an IP literal it listens on with its
    /// port (any IP when it listens on every interface).
    pub fn for_address(addr: SocketAddr) -> Allowed {
        Allowed {
            ip: addr.ip(),
            port: addr.port(),
        }
    }

    /// Whether `host` (`name:port`, `[v6]:port`) names this server.
    pub fn host(&self, host: &str) -> bool {
        let (name, port) = match host.rsplit_once(':') {
            Some((n, p)) if !n.is_empty() => (n, p),
            _ => return false,
        };
        if port.parse::<u16>().ok() != Some(self.port) {
            return false;
        }
        if name == "localhost" {
            return self.ip.is_loopback() || self.ip.is_unspecified();
        }
        let literal = name
            .strip_prefix('[')
            .and_then(|n| n.strip_suffix(']'))
            .unwrap_or(name);
        match literal.parse::<IpAddr>() {
            Ok(ip) => self.ip.is_unspecified() || ip == self.ip,
            Err(_) => false,
        }
    }

    /// Admits a request by its headers, or says why not.
    pub fn check(&self, headers: &HeaderMap) -> Result<(), String> {
        let host = headers
            .get(header::HOST)
            .and_then(|h| h.to_str().ok())
            .unwrap_or("");
        if !self.host(host) {
            return Err(format!(
                "refused: the Host header {:?} does not name this server (http://{}); open the address hpopt serve printed",
                crate::conventions::clip(host),
                self.shown()
            ));
        }
        if let Some(origin) = headers.get(header::ORIGIN) {
            let o = origin.to_str().unwrap_or("");
            let ok = o.strip_prefix("http://").is_some_and(|h| self.host(h));
            if !ok {
                return Err(format!(
                    "refused: a request from the page of another origin ({:?}); only http://{} may call this server",
                    crate::conventions::clip(o),
                    self.shown()
                ));
            }
        }
        Ok(())
    }

    fn shown(&self) -> String {
        SocketAddr::new(self.ip, self.port).to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: &str) -> Allowed {
        Allowed::for_address(s.parse().unwrap())
    }

    #[test]
    fn loopback_answers_its_own_names_only() {
        let a = at("127.0.0.1:8642");
        assert!(a.host("127.0.0.1:8642"));
        assert!(a.host("localhost:8642"));
        assert!(!a.host("127.0.0.1:8643"));
        assert!(!a.host("127.0.0.2:8642"));
        assert!(!a.host("evil.example:8642"));
        assert!(!a.host("127.0.0.1"));
        assert!(!a.host(""));
        let v6 = at("[::1]:9000");
        assert!(v6.host("[::1]:9000"));
        assert!(v6.host("localhost:9000"));
        assert!(!v6.host("127.0.0.1:9000"));
    }

    #[test]
    fn every_interface_answers_ip_literals_not_names() {
        let a = at("0.0.0.0:8642");
        assert!(a.host("192.168.1.20:8642"));
        assert!(!a.host("rebound.example:8642"));
        let b = at("192.168.1.20:8642");
        assert!(b.host("192.168.1.20:8642"));
        assert!(!b.host("localhost:8642"));
    }

    #[test]
    fn origins_must_be_this_server() {
        let a = at("127.0.0.1:8642");
        let mut h = HeaderMap::new();
        h.insert(header::HOST, "127.0.0.1:8642".parse().unwrap());
        assert!(a.check(&h).is_ok());
        h.insert(header::ORIGIN, "http://127.0.0.1:8642".parse().unwrap());
        assert!(a.check(&h).is_ok());
        for bad in [
            "http://evil.example",
            "null",
            "https://127.0.0.1:8642",
            "http://127.0.0.1:1",
        ] {
            h.insert(header::ORIGIN, bad.parse().unwrap());
            let e = a.check(&h).unwrap_err();
            assert!(e.contains("another origin") && e.contains(bad), "{e}");
        }
    }
}
