//! The animation viewer (feature `view`): scenes from trajectories, and the pages in headless Chromium.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

mod viewer_browser;
mod viewer_scene;
