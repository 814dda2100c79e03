//! Reading untrusted files with a size bound, so a 100 MB file or `/dev/zero` is
//! refused at once instead of eating memory.
use sim_core::error::InputError;
use std::io::Read;
use std::path::Path;

/// The largest file we read as a genome, path or settings (bytes).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// Reads a UTF-8 text file of at most `MAX_FILE_BYTES` bytes.
pub fn read_text_file(path: &Path) -> Result<String, InputError> {
    let file =
        std::fs::File::open(path).map_err(|e| InputError::whole(format!("cannot open: {e}")))?;
    if let Ok(meta) = file.metadata() {
        if meta.is_dir() {
            return Err(InputError::whole("is a directory, not a file"));
        }
        if meta.len() > MAX_FILE_BYTES {
            return Err(InputError::whole(format!(
                "is {} bytes, over the limit of {} bytes",
                meta.len(),
                MAX_FILE_BYTES
            )));
        }
    }
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| InputError::whole(format!("cannot read: {e}")))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(InputError::whole(format!(
            "is over the limit of {MAX_FILE_BYTES} bytes"
        )));
    }
    String::from_utf8(bytes).map_err(|e| InputError::whole(format!("is not UTF-8 text: {e}")))
}
