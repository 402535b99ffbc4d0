//! `POST /check`: the independent checker's verdict on a plan (the checker is not in the
//! library yet: answered 501 until it is).

use crate::error::ApiError;
use roboroute::model::Instance;

/// Checks the plan `text` against `inst`.
pub fn check(_inst: &Instance, _text: &str) -> Result<String, ApiError> {
    Err(ApiError {
        status: axum::http::StatusCode::NOT_IMPLEMENTED,
        message: "the checker is not available in this build".into(),
    })
}
