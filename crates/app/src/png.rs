//! PNG files of the page's images (the atlas's heat maps, the plots' export), through the `png`
//! crate that eframe's image loading already brings in.

/// The PNG file of a `width × height` image, `rgb` holding 3 bytes per pixel, row by row from
/// the top.
///
/// # Errors
/// When `rgb` does not hold `3 · width · height` bytes, or the image is empty.
pub fn encode_rgb(width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, String> {
    encode(width, height, png::ColorType::Rgb, rgb, &[])
}

/// As [`encode_rgb`], with `text` as the file's tEXt chunks (keyword, Latin-1 text).
///
/// # Errors
/// As [`encode_rgb`]'s.
pub fn encode_rgb_with_text(
    width: u32,
    height: u32,
    rgb: &[u8],
    text: &[(&str, &str)],
) -> Result<Vec<u8>, String> {
    encode(width, height, png::ColorType::Rgb, rgb, text)
}

/// As [`encode_rgb`], with 4 bytes per pixel (RGBA, not premultiplied).
///
/// # Errors
/// When `rgba` does not hold `4 · width · height` bytes, or the image is empty.
pub fn encode_rgba(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, String> {
    encode(width, height, png::ColorType::Rgba, rgba, &[])
}

fn encode(
    width: u32,
    height: u32,
    color: png::ColorType,
    pixels: &[u8],
    text: &[(&str, &str)],
) -> Result<Vec<u8>, String> {
    let channels = color.samples();
    let needed = channels * width as usize * height as usize;
    if width == 0 || height == 0 || pixels.len() != needed {
        return Err(format!(
            "png: {width} × {height} pixels need {needed} bytes, got {}",
            pixels.len()
        ));
    }
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(color);
    encoder.set_depth(png::BitDepth::Eight);
    for (keyword, value) in text {
        encoder
            .add_text_chunk((*keyword).to_owned(), (*value).to_owned())
            .map_err(|e| format!("png: {e}"))?;
    }
    let mut writer = encoder.write_header().map_err(|e| format!("png: {e}"))?;
    writer
        .write_image_data(pixels)
        .map_err(|e| format!("png: {e}"))?;
    writer.finish().map_err(|e| format!("png: {e}"))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn bad_sizes_are_refused() {
        assert!(encode_rgb(2, 2, &[0; 11]).is_err());
        assert!(encode_rgba(2, 2, &[0; 12]).is_err());
        assert!(encode_rgb(0, 2, &[]).is_err());
    }

    /// A PNG reader gets back every pixel.
    #[test]
    fn a_png_reader_reads_back_the_pixels() {
        let (w, h) = (300_u32, 250_u32);
        let rgb: Vec<u8> = (0..w * h * 3).map(|i| (i * 7 % 251) as u8).collect();
        let file = encode_rgb(w, h, &rgb).expect("encodes");
        let decoder = png::Decoder::new(std::io::Cursor::new(file));
        let mut reader = decoder.read_info().expect("a valid PNG");
        let mut back = vec![0; reader.output_buffer_size().expect("a size")];
        let info = reader.next_frame(&mut back).expect("one frame");
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(&back[..info.buffer_size()], &rgb[..], "pixels read back");
    }
}
