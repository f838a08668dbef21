//! The pictures of the guide (`src/guide.rs`) are embedded as base64 text: each text must be the encoding of the
//! PNG committed next to it, so that the page shows the file that `examples/guide_pictures.rs` drew.

/// Standard base64 (RFC 4648, with padding), the encoding of `examples/guide_pictures.rs`.
fn encode(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut text = String::new();
    for chunk in bytes.chunks(3) {
        let word = chunk.iter().enumerate().fold(0u32, |w, (i, &b)| w | u32::from(b) << (16 - 8 * i));
        for i in 0..4 {
            text.push(if i <= chunk.len() { char::from(ALPHABET[(word >> (18 - 6 * i) & 63) as usize]) } else { '=' });
        }
    }
    text
}

#[test]
fn base64_of_known_bytes() {
    assert_eq!(encode(b""), "");
    assert_eq!(encode(b"f"), "Zg==");
    assert_eq!(encode(b"fo"), "Zm8=");
    assert_eq!(encode(b"foobar"), "Zm9vYmFy");
}

#[test]
fn every_embedded_picture_is_its_png() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join("guide");
    let guide = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/guide.rs")).unwrap();
    // Every picture the guide embeds, found in the guide itself, so that a new chapter's is checked too.
    let names: Vec<&str> = guide
        .split("docs/guide/")
        .skip(1)
        .filter_map(|rest| rest.split_once(".png.b64").map(|(name, _)| name))
        .filter(|name| !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .collect();
    assert!(names.len() >= 8, "the guide embeds {names:?}");
    // And no picture in the folder is left out of the guide.
    for entry in std::fs::read_dir(&dir).unwrap() {
        let file = entry.unwrap().file_name().into_string().unwrap();
        if let Some(name) = file.strip_suffix(".png") {
            assert!(names.contains(&name), "docs/guide/{file} is not embedded in the guide");
        }
    }
    for name in names {
        let png = std::fs::read(dir.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        assert!(png.len() < 100_000, "{name}.png is {} bytes: keep the guide's pictures small", png.len());
        let text = std::fs::read_to_string(dir.join(format!("{name}.png.b64"))).unwrap();
        assert!(text == encode(&png), "{name}.png.b64 is not the encoding of {name}.png: run the example again");
        assert!(guide.contains(&format!("docs/guide/{name}.png.b64")), "the guide does not embed {name}");
    }
}
