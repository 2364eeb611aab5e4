//! Reading the files users give (rule files, workplaces, products, studies, levels,
//! criteria) with a bound on their size, so that a path to an endless device
//! (`source /dev/zero`, `layout = "/dev/zero"`) or a runaway file is an error, not a
//! read that never ends.

use std::io::Read;
use std::path::Path;

/// The largest input file read: far above any rule file or model (the largest Soar agent
/// here is a few hundred kilobytes), far below what would exhaust memory.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// The bytes of the file at `path`, or an error if it cannot be read or holds more than
/// [`MAX_INPUT_BYTES`].
pub fn read(path: impl AsRef<Path>) -> std::io::Result<Vec<u8>> {
    read_at_most(path.as_ref(), MAX_INPUT_BYTES)
}

fn read_at_most(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {limit} bytes, more than any input file holds"),
        ));
    }
    Ok(bytes)
}

/// The text of the file at `path` (UTF-8), as [`read`] bounds it.
pub fn read_to_string(path: impl AsRef<Path>) -> std::io::Result<String> {
    String::from_utf8(read(path)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_device_is_an_error_and_a_small_file_is_read() {
        // (A small bound, so the test reads a kilobyte, not the real bound's 256 MiB.)
        let dev = Path::new("/dev/zero");
        if dev.exists() {
            let e = read_at_most(dev, 1024).unwrap_err();
            assert!(e.to_string().contains("larger than 1024 bytes"), "{e}");
        }
        let p = std::env::temp_dir().join(format!("cognicell-input-{}.txt", std::process::id()));
        std::fs::write(&p, "sp {x}").unwrap();
        assert_eq!(read_to_string(&p).unwrap(), "sp {x}");
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(read_to_string(&p).is_err());
        std::fs::remove_file(&p).unwrap();
    }
}
