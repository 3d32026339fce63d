//! Reading PNG files that a user hands over (`compare`'s images, a clip's frames), with
//! errors in words that say what is wrong with the file, not the decoder's internals.

use std::io::{Cursor, Read};
use std::path::Path;

use anyhow::{Result, anyhow, bail};
use hand_model::diagnostic::{OpenRegularError, open_regular};
use image::{ImageError, ImageFormat, ImageReader, RgbaImage};

/// The most memory one decoded image may take (bytes): 16384 x 16384 RGBA, the largest frame
/// the renderer draws, is 1 GiB.
pub const MAX_DECODED_BYTES: u64 = 1 << 30;

/// The eight bytes every PNG file starts with.
const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

/// The PNG at `path`, as RGBA8. A file that is not a regular file, not a PNG, damaged, or
/// larger decoded than [`MAX_DECODED_BYTES`] gets an error naming it and saying which.
pub fn read(path: &Path) -> Result<RgbaImage> {
    let cannot_read = |e: std::io::Error| anyhow!("cannot read {}: {e}", path.display());
    let mut file = match open_regular(path) {
        Ok(file) => file,
        Err(OpenRegularError::Io(e)) => return Err(cannot_read(e)),
        Err(_) => bail!("{} is not a regular file: give a PNG image", path.display()),
    };
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(cannot_read)?;
    if !bytes.starts_with(PNG_SIGNATURE) {
        bail!(
            "{} is not a PNG image (it does not start with PNG's signature)",
            path.display()
        );
    }
    let mut reader = ImageReader::with_format(Cursor::new(&bytes), ImageFormat::Png);
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_DECODED_BYTES);
    reader.limits(limits);
    match reader.decode() {
        Ok(image) => Ok(image.to_rgba8()),
        Err(ImageError::Limits(_)) => {
            let declared = ImageReader::with_format(Cursor::new(&bytes), ImageFormat::Png)
                .into_dimensions()
                .map_or_else(|_| "a size".to_string(), |(w, h)| format!("{w}x{h} pixels"));
            bail!(
                "{} declares {declared}, more than the {} MiB that one decoded image may take",
                path.display(),
                MAX_DECODED_BYTES >> 20
            )
        }
        Err(ImageError::Unsupported(_)) => bail!(
            "{} uses a PNG feature this program cannot decode",
            path.display()
        ),
        Err(e) => bail!("{} is a damaged PNG: {}", path.display(), damage(&e)),
    }
}

/// What a decoding error says about the file, in words.
fn damage(error: &ImageError) -> &'static str {
    let said = error.to_string();
    if said.contains("CRC") {
        "a chunk's checksum does not match its data (the file was cut or changed)"
    } else if said.contains("EOF") || said.contains("end of") || said.contains("ended") {
        "it ends before its image data does (the file was cut short)"
    } else {
        "its data does not decode as an image"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_damaged_or_foreign_file_is_named_in_plain_words() {
        let dir = std::env::temp_dir().join(format!("hand-render-png-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = dir.join("good.png");
        RgbaImage::new(4, 4).save(&good).unwrap();
        assert_eq!(read(&good).unwrap().dimensions(), (4, 4));
        let mut bytes = std::fs::read(&good).unwrap();
        bytes[20] ^= 0xff; // inside IHDR: its CRC no longer matches
        let crc = dir.join("crc.png");
        std::fs::write(&crc, &bytes).unwrap();
        let e = read(&crc).unwrap_err().to_string();
        assert!(e.contains("checksum") && !e.contains("ChunkType"), "{e}");
        let text = dir.join("text.png");
        std::fs::write(&text, "hello").unwrap();
        let e = read(&text).unwrap_err().to_string();
        assert!(e.contains("not a PNG image"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
