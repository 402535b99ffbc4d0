//! The service's integration tests, one binary: the endpoints through the router (`api`), the
//! service under load and misbehaving clients (`load`), `POST /vroom` (`vroom`), random and
//! mutated bodies (`fuzz`), and the viewer in headless Chromium (`browser`, ignored unless asked
//! for: `.ci/browser-test` runs `cargo test -p roboroute-server --test service browser -- --ignored`).

mod api;
mod browser;
mod common;
mod fuzz;
mod load;
mod vroom;
