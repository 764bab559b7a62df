//! Paper B's `vs_vision` detector over OpenCV 4.6 through the `opencv` crate. Every image primitive OpenCV
//! provides is OpenCV's: conversion of camera buffers ([`convert`]), colour spaces, Gaussian smoothing, FAST
//! corners, HSV histograms and their comparison, `findHomography` (RANSAC or USAC-MAGSAC, with its
//! Levenberg–Marquardt refinement on the inliers) and the affine warps that make the training views
//! ([`train`]). What OpenCV on Debian lacks (BRIEF: no `xfeatures2d`), the matcher, the model format and the
//! confidence come from `core/vision2d`, working directly on the `Mat` buffers. [`colour`] is paper B's colour operator
//! (back-projection blobs), [`detect`] runs a frame against several models with both operators, [`annotate`] draws the result, [`orb`] is OpenCV's ORB pipeline, the benchmark's peer.
//!
//! Every OpenCV call returns a `Result` (the crate catches C++ exceptions), turned into [`Error`].

#![warn(missing_docs)]

pub mod annotate;
pub mod colour;
pub mod convert;
pub mod detect;
mod error;
pub mod orb;
pub mod train;

pub use error::Error;
