//! Errors of the service, answered as JSON `{"error": message}` with the status that fits:
//! 400 bad input, 408 body not sent in time, 413 body too large, 422 a well-formed request that cannot be planned as asked,
//! 503 every solver busy and the queue full (or the wait for a solver too long).

use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};

/// An error answered to the client.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{status}: {message}")]
pub struct ApiError {
    pub status: StatusCode,
    pub message: String,
}

impl ApiError {
    /// 400: the request is malformed; `message` names the field.
    pub fn bad(message: impl Into<String>) -> Self {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
        }
    }

    /// 413: the body is larger than the limit.
    pub fn too_large(limit: usize) -> Self {
        ApiError {
            status: StatusCode::PAYLOAD_TOO_LARGE,
            message: format!("body: larger than the limit of {limit} bytes"),
        }
    }

    /// 408: the client did not send its request's body within `limit`.
    pub fn timeout(limit: std::time::Duration) -> Self {
        ApiError {
            status: StatusCode::REQUEST_TIMEOUT,
            message: format!(
                "body: not received within the read timeout of {} s",
                limit.as_secs_f64()
            ),
        }
    }

    /// 422: well-formed but not plannable as asked.
    pub fn unprocessable(message: impl Into<String>) -> Self {
        ApiError {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            message: message.into(),
        }
    }

    /// 503: no solver free in time.
    pub fn busy(message: impl Into<String>) -> Self {
        ApiError {
            status: StatusCode::SERVICE_UNAVAILABLE,
            message: message.into(),
        }
    }

    /// 500: a fault of the service itself (a solver thread that failed); never caused by input.
    pub fn internal(message: impl Into<String>) -> Self {
        ApiError {
            status: StatusCode::INTERNAL_SERVER_ERROR,
            message: message.into(),
        }
    }

    /// The library's error on input: format and input errors are the client's (400), a request
    /// that cannot be planned as asked is 422.
    pub fn from_library(e: roboroute::Error) -> Self {
        match e {
            roboroute::Error::Invalid(m) => ApiError::unprocessable(m),
            other => ApiError::bad(other.to_string()),
        }
    }

    /// The body of the answer.
    pub fn body(&self) -> String {
        serde_json::json!({ "error": self.message }).to_string()
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let mut r = (
            self.status,
            [(header::CONTENT_TYPE, "application/json")],
            self.body(),
        )
            .into_response();
        if self.status == StatusCode::SERVICE_UNAVAILABLE {
            r.headers_mut()
                .insert(header::RETRY_AFTER, header::HeaderValue::from_static("1"));
        }
        r
    }
}
