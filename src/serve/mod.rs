//! `hpopt serve`: the design live in a browser. One page (embedded in the
//! binary, no network at run time) and a JSON API over HTTP on axum:
//!
//! * `GET /` — the page; `GET /api/model` — the opened design ([`Model`]);
//! * `POST /api/evaluate` — curves of a moved design, the target's value
//!   and gradient by point, the mechanism to draw ([`Evaluated`]);
//! * `GET /api/ws` — a WebSocket for the drag path: each text message is
//!   an evaluate request with an `id`, each answer `{"id", "ok"}` or
//!   `{"id", "error", "status"}` (a browser's fetch costs milliseconds a
//!   message does not);
//! * `POST /api/optimise` — the opened study run from the page's design,
//!   with its iterates ([`Optimised`]);
//! * `POST /api/save` — the design written to the output folder ([`Saved`]).
//!
//! Safe by default: bound to loopback unless told otherwise; every request
//! must name this server in `Host` (no DNS rebinding) and, when it carries
//! an `Origin`, this server's own origin (no other site's page may call
//! it); bodies are bounded ([`MAX_BODY_BYTES`]); a bad request gets the
//! message a file would (400), a design that does not assemble 422; the
//! page keeps at most one request in flight (it coalesces drags, so a
//! slow client never queues stale work) and the server runs one
//! optimisation at a time.

mod guard;
mod session;

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::{header, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};

pub use guard::Allowed;
pub use session::{
    Design, EvaluateRequest, Evaluated, Iterate, Model, Optimised, PointInfo, RequestError, Saved,
    Session, Target, MAX_METRICS, MAX_PAGE_STEPS,
};

/// Largest request body, bytes.
pub const MAX_BODY_BYTES: usize = 256 * 1024;

/// The page, embedded.
pub const PAGE: &str = include_str!("page.html");

struct App {
    session: Session,
    allowed: Allowed,
    optimising: AtomicBool,
    force: bool,
}

type Shared = Arc<App>;

fn error(status: StatusCode, message: String) -> Response {
    (status, Json(serde_json::json!({ "error": message }))).into_response()
}

impl IntoResponse for RequestError {
    fn into_response(self) -> Response {
        let status = match self {
            RequestError::Input(_) => StatusCode::BAD_REQUEST,
            RequestError::Unsolvable(_) => StatusCode::UNPROCESSABLE_ENTITY,
        };
        error(status, self.to_string())
    }
}

/// Runs `f` off the async threads; a panic is a 500 with its message, not
/// a dead server.
async fn blocking<T: serde::Serialize + Send + 'static>(
    f: impl FnOnce() -> Result<T, RequestError> + Send + 'static,
) -> Response {
    match tokio::task::spawn_blocking(f).await {
        Ok(Ok(v)) => Json(v).into_response(),
        Ok(Err(e)) => e.into_response(),
        Err(e) => error(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("the computation failed: {e}"),
        ),
    }
}

/// A JSON body, or the parser's message naming what is wrong (400).
fn body<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, Response> {
    serde_json::from_slice(bytes)
        .map_err(|e| error(StatusCode::BAD_REQUEST, format!("the request body: {e}")))
}

async fn page() -> Response {
    (
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CACHE_CONTROL, "no-store"),
        ],
        PAGE,
    )
        .into_response()
}

async fn model(State(app): State<Shared>) -> Response {
    Json(app.session.model()).into_response()
}

async fn evaluate(State(app): State<Shared>, bytes: axum::body::Bytes) -> Response {
    let r: EvaluateRequest = match body(&bytes) {
        Ok(r) => r,
        Err(e) => return e,
    };
    blocking(move || app.session.evaluate(&r)).await
}

async fn ws(State(app): State<Shared>, upgrade: WebSocketUpgrade) -> Response {
    upgrade
        .max_message_size(MAX_BODY_BYTES)
        .on_upgrade(move |socket| socket_session(app, socket))
}

/// `{"id": n, "points": …, "metrics": …}`: an evaluate request by socket.
#[derive(serde::Deserialize)]
struct SocketRequest {
    id: u64,
    #[serde(flatten)]
    request: serde_json::Value,
}

/// The JSON of a refused request on the socket.
fn refusal(id: Option<u64>, e: &RequestError) -> serde_json::Value {
    let status = match e {
        RequestError::Input(_) => 400,
        RequestError::Unsolvable(_) => 422,
    };
    serde_json::json!({ "id": id, "status": status, "error": e.to_string() })
}

/// Runs `f` off the async threads; a panic is a refusal, not a dead socket.
async fn off<T: Send + 'static>(
    f: impl FnOnce() -> Result<T, RequestError> + Send + 'static,
) -> Result<T, RequestError> {
    tokio::task::spawn_blocking(f).await.unwrap_or_else(|e| {
        Err(RequestError::Unsolvable(format!(
            "the computation failed: {e}"
        )))
    })
}

/// Answers each evaluate request on the socket in turn, in two messages:
/// the curves and the drawing first (`{"id", "ok"}`), then the target and
/// its gradient (`{"id", "target"}`); a refusal is `{"id", "status",
/// "error"}`. The page sends the next request only when the last is
/// answered whole, so no work goes stale.
async fn socket_session(app: Shared, mut socket: WebSocket) {
    while let Some(Ok(msg)) = socket.recv().await {
        let text = match msg {
            Message::Text(t) => t,
            Message::Close(_) => break,
            _ => continue,
        };
        let parsed = serde_json::from_str::<SocketRequest>(&text)
            .map_err(|e| (None, e))
            .and_then(|SocketRequest { id, request }| {
                serde_json::from_value::<EvaluateRequest>(request)
                    .map(|r| (id, r))
                    .map_err(|e| (Some(id), e))
            });
        let (id, r) = match parsed {
            Ok(v) => v,
            Err((id, e)) => {
                let bad = RequestError::Input(format!("the message: {e}"));
                if socket
                    .send(Message::Text(refusal(id, &bad).to_string().into()))
                    .await
                    .is_err()
                {
                    break;
                }
                continue;
            }
        };
        let a = app.clone();
        let k = r.target;
        let (answer, geo) = match off(move || a.session.curves(&r)).await {
            Ok((e, geo)) => (serde_json::json!({ "id": id, "ok": e }), Some(geo)),
            Err(e) => (refusal(Some(id), &e), None),
        };
        if socket
            .send(Message::Text(answer.to_string().into()))
            .await
            .is_err()
        {
            break;
        }
        let Some(geo) = geo else { continue };
        let a = app.clone();
        let answer = match off(move || a.session.target(&geo, k)).await {
            Ok(t) => serde_json::json!({ "id": id, "target": t }),
            Err(e) => refusal(Some(id), &e),
        };
        if socket
            .send(Message::Text(answer.to_string().into()))
            .await
            .is_err()
        {
            break;
        }
    }
}

async fn optimise(State(app): State<Shared>, bytes: axum::body::Bytes) -> Response {
    let d: Design = match body(&bytes) {
        Ok(r) => r,
        Err(e) => return e,
    };
    if app.optimising.swap(true, Ordering::SeqCst) {
        return error(
            StatusCode::CONFLICT,
            "an optimisation is already running; wait for it to finish".into(),
        );
    }
    let a = app.clone();
    let r = blocking(move || a.session.optimise(&d)).await;
    app.optimising.store(false, Ordering::SeqCst);
    r
}

async fn save(State(app): State<Shared>, bytes: axum::body::Bytes) -> Response {
    let d: Design = match body(&bytes) {
        Ok(r) => r,
        Err(e) => return e,
    };
    blocking(move || app.session.save(&d, app.force)).await
}

async fn check(State(app): State<Shared>, req: Request, next: Next) -> Response {
    match app.allowed.check(req.headers()) {
        Ok(()) => next.run(req).await,
        Err(why) => error(StatusCode::FORBIDDEN, why),
    }
}

/// The server's routes for `session`, answering only requests `allowed`
/// admits. `force` lets Save replace a result another command wrote.
pub fn router(session: Session, allowed: Allowed, force: bool) -> Router {
    let app = Arc::new(App {
        session,
        allowed,
        optimising: AtomicBool::new(false),
        force,
    });
    Router::new()
        .route("/", get(page))
        .route("/api/model", get(model))
        .route("/api/evaluate", post(evaluate))
        .route("/api/ws", get(ws))
        .route("/api/optimise", post(optimise))
        .route("/api/save", post(save))
        .layer(middleware::from_fn_with_state(app.clone(), check))
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .with_state(app)
}

/// Binds `addr` (port 0: any free port), tells `bound` the address, and
/// serves `session` until the process is stopped.
/// The address to show for a bound listener: `http://ADDR/`, the loopback
/// address in place of an unspecified one (0.0.0.0 listens everywhere,
/// but a browser opens the local machine).
pub fn url_of(local: SocketAddr) -> String {
    let shown = if local.ip().is_unspecified() {
        SocketAddr::new(std::net::Ipv4Addr::LOCALHOST.into(), local.port())
    } else {
        local
    };
    format!("http://{shown}/")
}

/// Opens `url` in the default browser (`open` on macOS, `xdg-open`
/// elsewhere); the warning to print when it cannot.
pub fn open_in_browser(url: &str) -> Result<(), String> {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    match std::process::Command::new(opener).arg(url).spawn() {
        Ok(_) => Ok(()),
        Err(e) => Err(format!(
            "cannot open a browser ({opener}: {e}); open {url} yourself"
        )),
    }
}

/// The warning for a host other machines can reach, if it is one.
pub fn exposure_warning(host: std::net::IpAddr, out: &std::path::Path) -> Option<String> {
    (!host.is_loopback()).then(|| {
        format!(
            "warning: listening on {host}, not loopback: other machines can reach this server and save designs into {}",
            out.display()
        )
    })
}

pub fn serve(
    session: Session,
    addr: SocketAddr,
    force: bool,
    bound: impl FnOnce(SocketAddr),
) -> Result<(), crate::Error> {
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| crate::Error::Usage(format!("cannot start the server: {e}")))?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await.map_err(|e| {
            crate::Error::Usage(format!(
                "cannot listen on {addr}: {e}; choose another --port (0 picks a free one)"
            ))
        })?;
        let local = listener
            .local_addr()
            .map_err(|e| crate::Error::Usage(format!("cannot listen on {addr}: {e}")))?;
        let app = router(session, Allowed::for_address(local), force);
        bound(local);
        // Each response goes out at once (no Nagle wait for an ACK).
        let listener = axum::serve::ListenerExt::tap_io(listener, |s| {
            let _ = s.set_nodelay(true);
        });
        axum::serve(listener, app)
            .await
            .map_err(|e| crate::Error::Usage(format!("the server stopped: {e}")))
    })
}
