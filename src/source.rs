//! The one place that owns the text of every input file.
//!
//! Stages never read files: the CLI adds texts here and hands stages a
//! [`FileId`]. Spans are byte ranges into a file's stored text.
//!
//! A capture can be far larger than anything worth keeping in memory, so a
//! file may also be stored as a *snippet*: a few lines cut out of a larger
//! file, remembered together with the line number they start at, so that a
//! diagnostic on line 80,412 of a 190 MB TRC still renders with the right
//! line number without keeping the whole capture.

use std::ops::Range;

/// Identifies one file (or snippet of a file) in a [`SourceMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A byte range in one file of the [`SourceMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Span {
    pub file: FileId,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(file: FileId, range: Range<usize>) -> Span {
        Span {
            file,
            start: range.start as u32,
            end: range.end as u32,
        }
    }

    pub fn range(&self) -> Range<usize> {
        self.start as usize..self.end as usize
    }

    /// The smallest span covering both; both must be in the same file.
    pub fn to(self, other: Span) -> Span {
        debug_assert_eq!(self.file, other.file);
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

/// One stored text.
#[derive(Debug, Clone)]
pub struct SourceFile {
    /// The name shown to users: the path as given on the command line, or
    /// `std/NAME` for an embedded std skeleton.
    pub name: String,
    pub text: String,
    /// The 0-based line index in the original file at which `text` starts
    /// (0 for whole files, larger for snippets).
    pub first_line: usize,
    line_starts: Vec<usize>,
}

impl SourceFile {
    fn new(name: String, text: String, first_line: usize) -> SourceFile {
        let line_starts = codespan_reporting::files::line_starts(&text).collect();
        SourceFile {
            name,
            text,
            first_line,
            line_starts,
        }
    }

    /// The 0-based line index of a byte offset, relative to `text`.
    pub fn line_index(&self, byte: usize) -> usize {
        match self.line_starts.binary_search(&byte) {
            Ok(line) => line,
            Err(next) => next.saturating_sub(1),
        }
    }

    /// The byte range of a 0-based line (relative to `text`), including its
    /// line end.
    pub fn line_range(&self, line_index: usize) -> Range<usize> {
        let start = self
            .line_starts
            .get(line_index)
            .copied()
            .unwrap_or(self.text.len());
        let end = self
            .line_starts
            .get(line_index + 1)
            .copied()
            .unwrap_or(self.text.len());
        start..end
    }

    /// 1-based line and column (columns count characters) of a byte
    /// offset, as the user sees them in the original file.
    pub fn line_column(&self, byte: usize) -> (usize, usize) {
        let byte = byte.min(self.text.len());
        let line = self.line_index(byte);
        let range = self.line_range(line);
        let column = codespan_reporting::files::column_index(&self.text, range, byte) + 1;
        (self.first_line + line + 1, column)
    }
}

/// Every text the compiler has seen in this run.
#[derive(Debug, Default, Clone)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Stores a whole file's text.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.add_snippet(name, text, 0)
    }

    /// Stores some lines of a larger file; `first_line` is the 0-based line
    /// index in the original file of the snippet's first line.
    pub fn add_snippet(
        &mut self,
        name: impl Into<String>,
        text: impl Into<String>,
        first_line: usize,
    ) -> FileId {
        let id = FileId(self.files.len() as u32);
        self.files
            .push(SourceFile::new(name.into(), text.into(), first_line));
        id
    }

    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    pub fn name(&self, id: FileId) -> &str {
        &self.get(id).name
    }

    pub fn text(&self, id: FileId) -> &str {
        &self.get(id).text
    }

    /// The text a span covers.
    pub fn slice(&self, span: Span) -> &str {
        self.text(span.file).get(span.range()).unwrap_or("")
    }

    /// Finds a whole file (not a snippet) by its name.
    pub fn find(&self, name: &str) -> Option<FileId> {
        self.files
            .iter()
            .position(|f| f.name == name && f.first_line == 0)
            .map(|i| FileId(i as u32))
    }

    pub fn len(&self) -> usize {
        self.files.len()
    }

    pub fn is_empty(&self) -> bool {
        self.files.is_empty()
    }
}

impl<'a> codespan_reporting::files::Files<'a> for SourceMap {
    type FileId = FileId;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        self.files
            .get(id.0 as usize)
            .map(|f| f.name.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn source(&'a self, id: FileId) -> Result<&'a str, codespan_reporting::files::Error> {
        self.files
            .get(id.0 as usize)
            .map(|f| f.text.as_str())
            .ok_or(codespan_reporting::files::Error::FileMissing)
    }

    fn line_index(
        &'a self,
        id: FileId,
        byte_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let file = self
            .files
            .get(id.0 as usize)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        Ok(file.line_index(byte_index))
    }

    fn line_number(
        &'a self,
        id: FileId,
        line_index: usize,
    ) -> Result<usize, codespan_reporting::files::Error> {
        let file = self
            .files
            .get(id.0 as usize)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        Ok(file.first_line + line_index + 1)
    }

    fn line_range(
        &'a self,
        id: FileId,
        line_index: usize,
    ) -> Result<Range<usize>, codespan_reporting::files::Error> {
        let file = self
            .files
            .get(id.0 as usize)
            .ok_or(codespan_reporting::files::Error::FileMissing)?;
        Ok(file.line_range(line_index))
    }
}

/// A file's bytes that are not UTF-8, decoded for showing: the bad bytes
/// became U+FFFD, and `bad` is the first one's range in `lossy` (it starts
/// at the same offset as in the bytes).
pub struct NotUtf8 {
    pub lossy: String,
    pub bad: std::ops::Range<usize>,
}

/// An I/O error in plain words, without the OS error number.
pub fn plain_io_error(err: &std::io::Error) -> String {
    match err.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let text = err.to_string();
            match text.find(" (os error") {
                Some(i) => text[..i].to_string(),
                None => text,
            }
        }
    }
}

/// The text of a file's bytes, or what a diagnostic about them shows.
pub fn decode_utf8(bytes: Vec<u8>) -> Result<String, NotUtf8> {
    String::from_utf8(bytes).map_err(|err| {
        let offset = err.utf8_error().valid_up_to();
        let lossy = String::from_utf8_lossy(err.as_bytes()).into_owned();
        let end = lossy[offset..]
            .chars()
            .next()
            .map_or(offset, |c| offset + c.len_utf8());
        NotUtf8 {
            lossy,
            bad: offset..end,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snippet_lines_are_numbered_as_in_the_original_file() {
        let mut map = SourceMap::new();
        let id = map.add_snippet("big.trc", "12\t0.1\t1\t2\t3\t4\n", 80_411);
        assert_eq!(map.get(id).line_column(3), (80_412, 4));
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let mut map = SourceMap::new();
        let id = map.add("a.skel", "é = x\nsecond");
        assert_eq!(map.get(id).line_column(3), (1, 3));
        assert_eq!(map.get(id).line_column(9), (2, 3));
    }
}
