//! The exports of the WebAssembly module, plain `extern "C"` functions over linear memory:
//!
//! 1. `piezowing_alloc(len)` reserves `len` bytes; the page writes UTF-8 JSON there;
//! 2. `piezowing_load(ptr, len)` reads the explorer's data once, `piezowing_explore(ptr, len)`
//!    computes the point of one redraw from the inputs, and `piezowing_curves()` its lift
//!    curves (drawn just after the point); each returns 0 on success and 1 on an error;
//! 3. the reply, JSON `{"ok": …}` or `{"error": {"kind", "message", "key"}}`, is at
//!    `piezowing_reply_ptr()`, of
//!    `piezowing_reply_len()` bytes, until the next call;
//! 4. `piezowing_free(ptr, len)` returns the input's bytes.
//!
//! Every failure of the input or the model is a reply, not a panic: the core checks the inputs
//! by the command line's rules before the model runs, and returns its errors as values.

use std::cell::RefCell;

use piezowing_model::error::{Error, Result};

use crate::{explore_point_json, read_data, CurveSource, ExplorerData, Reply};

thread_local! {
    static DATA: RefCell<Option<ExplorerData>> = const { RefCell::new(None) };
    static REPLY: RefCell<Vec<u8>> = const { RefCell::new(Vec::new()) };
    /// The lift curves' source of the last redraw that drew a point.
    static CURVES: RefCell<Option<CurveSource>> = const { RefCell::new(None) };
}

fn set_reply(text: String) {
    REPLY.with(|r| *r.borrow_mut() = text.into_bytes());
}

/// The bytes at (`ptr`, `len`) as text, or an error reply.
///
/// # Safety
/// `ptr` must point to `len` initialised bytes (from [`piezowing_alloc`]).
unsafe fn text<'a>(ptr: *const u8, len: usize) -> Result<&'a str> {
    if ptr.is_null() {
        return Err(Error::invalid(
            "input",
            "(null pointer)",
            "must be UTF-8 JSON",
        ));
    }
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    std::str::from_utf8(bytes)
        .map_err(|e| Error::invalid("input", "(bytes)", format!("is not UTF-8: {e}")))
}

/// Reserve `len` bytes for an input; the page frees them with [`piezowing_free`].
#[unsafe(no_mangle)]
pub extern "C" fn piezowing_alloc(len: usize) -> *mut u8 {
    let mut buffer = Vec::<u8>::with_capacity(len.max(1));
    let ptr = buffer.as_mut_ptr();
    std::mem::forget(buffer);
    ptr
}

/// Free bytes reserved by [`piezowing_alloc`].
///
/// # Safety
/// `ptr` and `len` must be those of one earlier [`piezowing_alloc`], freed once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn piezowing_free(ptr: *mut u8, len: usize) {
    if !ptr.is_null() {
        drop(unsafe { Vec::from_raw_parts(ptr, 0, len.max(1)) });
    }
}

/// Read the explorer's data (JSON); 0 on success, 1 with an error reply.
///
/// # Safety
/// `ptr` must point to `len` initialised bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn piezowing_load(ptr: *const u8, len: usize) -> u32 {
    let result = unsafe { text(ptr, len) }.and_then(read_data);
    match result {
        Ok(data) => {
            let names: Vec<String> = data.configurations.iter().map(|c| c.name.clone()).collect();
            DATA.with(|d| *d.borrow_mut() = Some(data));
            set_reply(Reply::Ok(names).to_json());
            0
        }
        Err(e) => {
            set_reply(Reply::<()>::of(Err(e)).to_json());
            1
        }
    }
}

/// One redraw from the inputs (JSON); 0 on success, 1 with an error reply.
///
/// # Safety
/// `ptr` must point to `len` initialised bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn piezowing_explore(ptr: *const u8, len: usize) -> u32 {
    let (reply, source) = match unsafe { text(ptr, len) } {
        Ok(inputs) => DATA.with(|d| match d.borrow().as_ref() {
            Some(data) => explore_point_json(data, inputs),
            None => (
                Reply::of(Err(Error::invalid(
                    "explorer data",
                    "(none)",
                    "no explorer data loaded (call piezowing_load first)",
                ))),
                None,
            ),
        }),
        Err(e) => (Reply::of(Err(e)), None),
    };
    let failed = matches!(reply, Reply::Error(_));
    set_reply(reply.to_json());
    CURVES.with(|c| *c.borrow_mut() = source);
    u32::from(failed)
}

/// The lift curves of the last redraw that drew a point; 0 on success, 1 with an error reply
/// (no such redraw, or no structural solution to fly on).
#[unsafe(no_mangle)]
pub extern "C" fn piezowing_curves() -> u32 {
    let reply = CURVES.with(|c| match c.borrow().as_ref() {
        Some(source) => Reply::from(source.curves()),
        None => Reply::of(Err(Error::invalid(
            "lift curves",
            "(none)",
            "no redraw to fly them from (call piezowing_explore first, with valid inputs)",
        ))),
    });
    let failed = matches!(reply, Reply::Error(_));
    set_reply(reply.to_json());
    u32::from(failed)
}

/// Where the last reply is.
#[unsafe(no_mangle)]
pub extern "C" fn piezowing_reply_ptr() -> *const u8 {
    REPLY.with(|r| r.borrow().as_ptr())
}

/// The last reply's length in bytes.
#[unsafe(no_mangle)]
pub extern "C" fn piezowing_reply_len() -> usize {
    REPLY.with(|r| r.borrow().len())
}
