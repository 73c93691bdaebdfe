//! rosbag2 files read directly: a bag folder (`metadata.yaml` beside `.mcap` or `.db3`
//! files), one `.mcap` file or one `.db3` file.
//!
//! MCAP is read with Foxglove's `mcap` crate (zstd- and lz4-compressed chunks, chunk CRCs
//! checked); SQLite 3 with `rusqlite` (its `topics` and `messages` tables). One pass reads every
//! topic's name, type and message count, and keeps the messages of the topics asked for.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::Ros2Error;

/// How a bag is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// MCAP files.
    Mcap,
    /// SQLite 3 files (`.db3`).
    Sqlite,
}

impl Storage {
    /// Its name as `metadata.yaml` gives it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Mcap => "mcap",
            Self::Sqlite => "sqlite3",
        }
    }
}

/// One topic of a bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// `/joint_states`.
    pub name: String,
    /// `sensor_msgs/msg/JointState`.
    pub type_name: String,
    /// The serialization (`cdr`).
    pub encoding: String,
    /// Messages on it.
    pub count: u64,
}

/// The messages of one topic, in receive order, in one buffer.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct TopicMessages {
    /// Receive (log) time of each message, ns.
    pub log_time_ns: Vec<i64>,
    ends: Vec<usize>,
    data: Vec<u8>,
}

impl TopicMessages {
    fn push(&mut self, log_time_ns: i64, data: &[u8]) {
        self.log_time_ns.push(log_time_ns);
        self.data.extend_from_slice(data);
        self.ends.push(self.data.len());
    }

    /// How many.
    #[must_use]
    pub fn len(&self) -> usize {
        self.log_time_ns.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.log_time_ns.is_empty()
    }

    /// Message `i`: its receive time and its serialized bytes.
    #[must_use]
    pub fn get(&self, i: usize) -> Option<(i64, &[u8])> {
        let start = if i == 0 { 0 } else { *self.ends.get(i - 1)? };
        let end = *self.ends.get(i)?;
        Some((*self.log_time_ns.get(i)?, self.data.get(start..end)?))
    }

    /// Messages sorted by receive time, ties kept in file order (split bags, chunks out of
    /// order).
    fn sorted(self) -> Self {
        if self.log_time_ns.is_sorted() {
            return self;
        }
        let mut order: Vec<usize> = (0..self.len()).collect();
        order.sort_by_key(|&i| self.log_time_ns.get(i).copied().unwrap_or(0));
        let mut out = Self::default();
        for i in order {
            if let Some((t, d)) = self.get(i) {
                out.push(t, d);
            }
        }
        out
    }
}

/// A bag read: every topic, the span, and the messages of the topics asked for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bag {
    /// The path as given (folder or file).
    pub path: PathBuf,
    /// How it is stored.
    pub storage: Storage,
    /// The files read, in order.
    pub files: Vec<PathBuf>,
    /// Every topic, by name.
    pub topics: Vec<TopicInfo>,
    /// The first and last receive times over every message, ns (`None`: no messages).
    pub span_ns: Option<(i64, i64)>,
    /// The messages of the topics asked for.
    pub messages: HashMap<String, TopicMessages>,
}

impl Bag {
    /// The topics as a message lists them: name, type and count of each.
    #[must_use]
    pub fn topic_list(&self) -> String {
        if self.topics.is_empty() {
            return "the bag has no topics".into();
        }
        let items: Vec<String> = self
            .topics
            .iter()
            .map(|t| format!("'{}' ({}, {} messages)", t.name, t.type_name, t.count))
            .collect();
        format!("topics present: {}", items.join(", "))
    }

    /// A topic by name, or an error listing the topics present.
    ///
    /// # Errors
    /// No such topic.
    pub fn topic(&self, name: &str) -> Result<&TopicInfo, Ros2Error> {
        self.topics.iter().find(|t| t.name == name).ok_or_else(|| {
            Ros2Error::topic(
                &self.path,
                name,
                format!("no such topic in the bag; {}", self.topic_list()),
            )
        })
    }
}

/// The largest bag file read (it is read into memory whole).
pub const MAX_BAG_FILE_BYTES: u64 = 8 << 30;

/// Reads a bag, keeping the messages of the topics for which `keep(name, type)` holds.
///
/// # Errors
/// A missing or unreadable file, a `metadata.yaml` that cannot be read, a corrupt or truncated
/// MCAP (a chunk whose CRC or compression is wrong), an SQLite file without rosbag2's tables.
pub fn read_bag(path: &Path, keep: &dyn Fn(&str, &str) -> bool) -> Result<Bag, Ros2Error> {
    let (storage, files) = bag_files(path)?;
    let mut topics: Vec<TopicInfo> = Vec::new();
    let mut messages: HashMap<String, TopicMessages> = HashMap::new();
    let mut span: Option<(i64, i64)> = None;
    for file in &files {
        match storage {
            Storage::Mcap => read_mcap(file, keep, &mut topics, &mut messages, &mut span)?,
            Storage::Sqlite => read_db3(file, keep, &mut topics, &mut messages, &mut span)?,
        }
    }
    let messages = messages.into_iter().map(|(k, v)| (k, v.sorted())).collect();
    Ok(Bag {
        path: path.to_path_buf(),
        storage,
        files,
        topics,
        span_ns: span,
        messages,
    })
}

#[derive(Debug, Deserialize)]
struct Metadata {
    rosbag2_bagfile_information: Information,
}

#[derive(Debug, Deserialize)]
struct Information {
    storage_identifier: String,
    #[serde(default)]
    relative_file_paths: Vec<String>,
    #[serde(default)]
    compression_mode: Option<String>,
    #[serde(default)]
    compression_format: Option<String>,
}

fn storage_of(file: &Path) -> Option<Storage> {
    match file.extension().and_then(|e| e.to_str()) {
        Some("mcap") => Some(Storage::Mcap),
        Some("db3") => Some(Storage::Sqlite),
        _ => None,
    }
}

/// The storage and the files of a bag path.
fn bag_files(path: &Path) -> Result<(Storage, Vec<PathBuf>), Ros2Error> {
    let meta = std::fs::metadata(path)
        .map_err(|e| Ros2Error::file(path, format!("cannot read the bag: {e}")))?;
    if meta.is_file() {
        let Some(storage) = storage_of(path) else {
            return Err(Ros2Error::file(
                path,
                "not a bag: give a rosbag2 folder (metadata.yaml beside .mcap or .db3 files), \
                 a .mcap file or a .db3 file"
                    .into(),
            ));
        };
        return Ok((storage, vec![path.to_path_buf()]));
    }
    if !meta.is_dir() {
        return Err(Ros2Error::file(path, "neither a file nor a folder".into()));
    }
    let metadata_path = path.join("metadata.yaml");
    if metadata_path.is_file() {
        let text = std::fs::read_to_string(&metadata_path)
            .map_err(|e| Ros2Error::file(&metadata_path, format!("cannot read: {e}")))?;
        let m: Metadata = serde_norway::from_str(&text).map_err(|e| {
            Ros2Error::file(&metadata_path, format!("not a rosbag2 metadata file: {e}"))
        })?;
        let info = m.rosbag2_bagfile_information;
        let mode = info.compression_mode.unwrap_or_default();
        if !mode.is_empty() && !mode.eq_ignore_ascii_case("none") {
            return Err(Ros2Error::file(
                &metadata_path,
                format!(
                    "compression_mode {mode} ({}) is not read; decompress the bag first \
                     (ros2 bag decompress), or record with MCAP's chunk compression",
                    info.compression_format.unwrap_or_default()
                ),
            ));
        }
        let storage = match info.storage_identifier.as_str() {
            "mcap" => Storage::Mcap,
            "sqlite3" => Storage::Sqlite,
            other => {
                return Err(Ros2Error::file(
                    &metadata_path,
                    format!("storage_identifier '{other}' is neither mcap nor sqlite3"),
                ));
            }
        };
        let files: Vec<PathBuf> = info
            .relative_file_paths
            .iter()
            .map(|f| path.join(f))
            .collect();
        if files.is_empty() {
            return Err(Ros2Error::file(
                &metadata_path,
                "relative_file_paths is empty".into(),
            ));
        }
        for f in &files {
            if !f.is_file() {
                return Err(Ros2Error::file(
                    &metadata_path,
                    format!(
                        "relative_file_paths names {}, which does not exist",
                        f.display()
                    ),
                ));
            }
        }
        return Ok((storage, files));
    }
    // No metadata.yaml: every .mcap or .db3 file in the folder, by name.
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| Ros2Error::file(path, format!("cannot list the folder: {e}")))?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| storage_of(p).is_some())
        .collect();
    files.sort();
    let storages: Vec<Storage> = files.iter().filter_map(|f| storage_of(f)).collect();
    match storages.first() {
        None => Err(Ros2Error::file(
            path,
            "the folder has no metadata.yaml and no .mcap or .db3 file".into(),
        )),
        Some(&s) if storages.iter().all(|&x| x == s) => Ok((s, files)),
        Some(_) => Err(Ros2Error::file(
            path,
            "the folder holds both .mcap and .db3 files and no metadata.yaml to say which".into(),
        )),
    }
}

fn read_file_bytes(file: &Path) -> Result<Vec<u8>, Ros2Error> {
    let meta =
        std::fs::metadata(file).map_err(|e| Ros2Error::file(file, format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(Ros2Error::file(file, "not a regular file".into()));
    }
    if meta.len() > MAX_BAG_FILE_BYTES {
        return Err(Ros2Error::file(
            file,
            format!(
                "{} bytes, more than the {} read at most",
                meta.len(),
                MAX_BAG_FILE_BYTES
            ),
        ));
    }
    std::fs::read(file).map_err(|e| Ros2Error::file(file, format!("cannot read: {e}")))
}

fn widen(span: &mut Option<(i64, i64)>, t: i64) {
    *span = Some(match *span {
        None => (t, t),
        Some((a, b)) => (a.min(t), b.max(t)),
    });
}

fn add_topic(topics: &mut Vec<TopicInfo>, name: &str, type_name: &str, encoding: &str) -> usize {
    if let Some(i) = topics.iter().position(|t| t.name == name) {
        return i;
    }
    topics.push(TopicInfo {
        name: name.to_owned(),
        type_name: type_name.to_owned(),
        encoding: encoding.to_owned(),
        count: 0,
    });
    topics.len() - 1
}

fn read_mcap(
    file: &Path,
    keep: &dyn Fn(&str, &str) -> bool,
    topics: &mut Vec<TopicInfo>,
    messages: &mut HashMap<String, TopicMessages>,
    span: &mut Option<(i64, i64)>,
) -> Result<(), Ros2Error> {
    let bytes = read_file_bytes(file)?;
    let corrupt = |n: usize, e: &dyn std::fmt::Display| {
        Ros2Error::file(
            file,
            format!("corrupt or truncated MCAP after {n} messages: {e}"),
        )
    };
    let options = mcap::read::Options::ValidateChunkCrcs.into();
    let stream = mcap::read::RawMessageStream::new_with_options(&bytes, options)
        .map_err(|e| corrupt(0, &e))?;
    // Per channel id: the topic's index and whether its messages are kept.
    let mut channels: HashMap<u16, (usize, bool)> = HashMap::new();
    let mut stream = stream;
    let mut n = 0usize;
    while let Some(item) = stream.next() {
        let message = item.map_err(|e| corrupt(n, &e))?;
        let id = message.header.channel_id;
        let (topic, kept) = if let Some(&c) = channels.get(&id) {
            c
        } else {
            let Some(channel) = stream.get_channel(id) else {
                return Err(corrupt(n, &format!("message on unknown channel {id}")));
            };
            let type_name = channel
                .schema
                .as_ref()
                .map_or_else(String::new, |s| s.name.clone());
            let i = add_topic(
                topics,
                &channel.topic,
                &type_name,
                &channel.message_encoding,
            );
            let kept = keep(&channel.topic, &type_name);
            channels.insert(id, (i, kept));
            (i, kept)
        };
        let t = i64::try_from(message.header.log_time).unwrap_or(i64::MAX);
        widen(span, t);
        if let Some(info) = topics.get_mut(topic) {
            info.count += 1;
            if kept {
                messages
                    .entry(info.name.clone())
                    .or_default()
                    .push(t, &message.data);
            }
        }
        n += 1;
    }
    Ok(())
}

fn read_db3(
    file: &Path,
    keep: &dyn Fn(&str, &str) -> bool,
    topics: &mut Vec<TopicInfo>,
    messages: &mut HashMap<String, TopicMessages>,
    span: &mut Option<(i64, i64)>,
) -> Result<(), Ros2Error> {
    use rusqlite::{Connection, OpenFlags};
    let meta =
        std::fs::metadata(file).map_err(|e| Ros2Error::file(file, format!("cannot read: {e}")))?;
    if !meta.is_file() {
        return Err(Ros2Error::file(file, "not a regular file".into()));
    }
    let sql = |e: rusqlite::Error| {
        Ros2Error::file(
            file,
            format!("not a readable rosbag2 SQLite file (tables topics, messages): {e}"),
        )
    };
    let db = Connection::open_with_flags(file, OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(sql)?;
    let mut stmt = db
        .prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")
        .map_err(sql)?;
    let rows = stmt
        .query_map([], |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, String>(1)?,
                r.get::<_, String>(2)?,
                r.get::<_, String>(3)?,
            ))
        })
        .map_err(sql)?;
    let mut by_id: HashMap<i64, (usize, bool)> = HashMap::new();
    for row in rows {
        let (id, name, type_name, encoding) = row.map_err(sql)?;
        let i = add_topic(topics, &name, &type_name, &encoding);
        by_id.insert(id, (i, keep(&name, &type_name)));
    }
    let mut stmt = db
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(sql)?;
    let mut rows = stmt.query([]).map_err(sql)?;
    while let Some(row) = rows.next().map_err(sql)? {
        let id: i64 = row.get(0).map_err(sql)?;
        let t: i64 = row.get(1).map_err(sql)?;
        widen(span, t);
        let Some(&(topic, kept)) = by_id.get(&id) else {
            return Err(Ros2Error::file(
                file,
                format!("a message at {t} ns names topic id {id}, which the topics table lacks"),
            ));
        };
        if let Some(info) = topics.get_mut(topic) {
            info.count += 1;
            if kept {
                let data = row.get_ref(2).map_err(sql)?.as_blob().map_err(|e| {
                    Ros2Error::topic(file, &info.name, format!("message data is not a blob: {e}"))
                })?;
                messages.entry(info.name.clone()).or_default().push(t, data);
            }
        }
    }
    Ok(())
}
