"""rosbag2-compatible MCAP bags, written and read without ROS.

A bag is a directory with ``metadata.yaml`` (rosbag2's ``rosbag2_bagfile_information``) and one
``.mcap`` file holding serialized CDR messages under ``ros2msg`` schemas. Schemas are built from
the installed ``.msg`` files: the type's own text, then each dependency after a line of 80 ``=``
and ``MSG: pkg/Type``, spelled as the field spells it (``std_msgs/Header``, not
``std_msgs/msg/Header``: Rerun only resolves the short form). Chunks are zstd-compressed and
flushed at least every ``flush_period`` seconds, so after a crash the file is readable up to the
last flushed chunk; :func:`repair` then rebuilds the summary and ``metadata.yaml``.
"""

from __future__ import annotations

import os
import re
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import yaml

__all__ = [
    "BagError",
    "BagMessage",
    "BagWriter",
    "TopicFilter",
    "bag_info",
    "mcap_files",
    "msg_definition",
    "read_messages",
    "installed_type_hash",
    "repair",
]

SEPARATOR = "=" * 80
BUILTIN_TYPES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
}


COMPRESSION = {"zstd": "ZSTD", "lz4": "LZ4", "none": "NONE", "": "NONE"}
"""Chunk compression names (rosbag2's ``--compression-format zstd``; MCAP also has lz4)."""


class BagError(ValueError):
    """A file or directory that is not a readable bag, or a message type that is unknown."""


def _msg_file(type_name: str, suffix: str = ".msg") -> Path:
    pkg, _, name = type_name.replace("/msg/", "/").partition("/")
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    for prefix in prefixes:
        path = Path(prefix) / "share" / pkg / "msg" / f"{name}{suffix}"
        if path.is_file():
            return path
    raise BagError(f"unknown message type {type_name!r}: no {pkg}/msg/{name}{suffix} under "
                   f"AMENT_PREFIX_PATH ({len(prefixes)} prefixes)")


def installed_type_hash(type_name: str) -> str:
    """The installed type's RIHS01 hash (from rosidl's ``.json`` beside its ``.msg``), as
    publishers announce it and rosbag2 writes it into ``metadata.yaml``; '' when not found."""
    import json

    try:
        hashes = json.loads(_msg_file(type_name, ".json").read_text())["type_hashes"]
    except (BagError, KeyError, ValueError):
        return ""
    full = type_name if "/msg/" in type_name else type_name.replace("/", "/msg/", 1)
    return next((h["hash_string"] for h in hashes if h["type_name"] == full), "")


def _field_types(text: str, pkg: str) -> list[str]:
    """Non-builtin field types of a .msg text, as spelled (``Header`` -> ``std_msgs/Header``)."""
    out = []
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if not line or re.match(r"^\S+\s+\w+\s*=", line):
            continue  # blank, comment or constant
        base = re.sub(r"\[.*?\]$", "", line.split()[0]).split("<=")[0]
        if base in BUILTIN_TYPES:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        elif "/" not in base:
            base = f"{pkg}/{base}"
        out.append(base)
    return out


def msg_definition(type_name: str) -> str:
    """The ``ros2msg`` schema text of ``type_name`` (``pkg/msg/Type`` or ``pkg/Type``)."""
    pkg, _, _ = type_name.partition("/")
    root = _msg_file(type_name).read_text()
    parts, seen = [root.rstrip("\n")], set()
    todo = _field_types(root, pkg)
    while todo:
        dep = todo.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = _msg_file(dep).read_text()
        parts.append(f"{SEPARATOR}\nMSG: {dep}\n{text.rstrip(chr(10))}")
        todo.extend(_field_types(text, dep.split("/")[0]))
    return "\n".join(parts) + "\n"


def qos_profiles(latched: bool) -> list[dict]:
    """rosbag2's offered-QoS list for a reliable topic, transient local when ``latched``."""
    forever = {"sec": 2147483647, "nsec": 4294967295}
    return [{"history": "keep_last", "depth": 1 if latched else 10, "reliability": "reliable",
             "durability": "transient_local" if latched else "volatile", "deadline": forever,
             "lifespan": forever, "liveliness": "automatic",
             "liveliness_lease_duration": forever, "avoid_ros_namespace_conventions": False}]


class BagWriter:
    """Writes one rosbag2-compatible MCAP bag directory, in one file or split into several.

    :param path: the bag directory (created; must not hold a bag already: nothing recorded is
        overwritten).
    :param compression: ``zstd`` (default), ``lz4`` or ``none``.
    :param flush_period: longest time in seconds between chunk flushes to disk.
    :param max_file_bytes: start the next file (``NAME_1.mcap``, ...) once the open one holds
        this many bytes of messages before compression (0: no size limit), as rosbag2's
        ``--max-bag-size``.
    :param max_file_seconds: start the next file once the open one spans this long (0: none).
    :param resume: continue a bag whose writer died (``.mcap`` files, no ``metadata.yaml``): the
        torn file is rebuilt from its readable records (see :func:`repair`) and writing goes on
        in the next file. A finished bag is still refused.

    Every file carries every topic, and a latched topic's last message is written again at the
    start of each new file (with its original log time), so a file read on its own still has
    the current context.
    """

    def __init__(self, path: str | Path, compression: str = "zstd", flush_period: float = 1.0,
                 max_file_bytes: int = 0, max_file_seconds: float = 0.0,
                 resume: bool = False) -> None:
        from mcap.writer import CompressionType

        self.path = Path(path)
        earlier = _by_split_index(self.path.glob("*.mcap"))
        if (self.path / "metadata.yaml").exists() or (earlier and not resume):
            raise BagError(f"{self.path} already holds a bag; choose another name")
        if compression not in COMPRESSION:
            raise BagError(f"compression {compression!r}: use one of {sorted(COMPRESSION)}")
        self.resumed_files = len(earlier)
        for file in earlier:  # the one the dead writer had open has no summary yet
            _counts_rebuilding_if_torn(file)
        self.path.mkdir(parents=True, exist_ok=True)
        self._compression = getattr(CompressionType, COMPRESSION[compression])
        self.flush_period = flush_period
        self.max_file_bytes, self.max_file_seconds = max_file_bytes, max_file_seconds
        self._topics: dict[str, tuple[str, bool, dict]] = {}  # type, latched, channel metadata
        self._latest_latched: dict[str, tuple[int, bytes]] = {}
        self._counts: dict[str, int] = {}
        self.file_index = -1
        if earlier:
            m = re.search(r"_(\d+)$", earlier[-1].stem)
            self.file_index = int(m.group(1)) if m else len(earlier) - 1
        self.closed = False
        self._open_file()

    def _open_file(self) -> None:
        from mcap.writer import Writer

        self.file_index += 1
        self.file_path = self.path / f"{self.path.name}_{self.file_index}.mcap"
        self._file = open(self.file_path, "wb")  # closed in split() or close()
        self._writer = Writer(self._file, compression=self._compression)
        self._writer.start(profile="ros2", library="lexpol")
        self._file_start = time.monotonic()
        self._file_bytes = 0
        self._last_flush = time.monotonic()
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        for topic in self._topics:
            self._register(topic)
        for topic, (log_time, data) in self._latest_latched.items():
            self._add(topic, data, log_time)

    def _register(self, topic: str) -> None:
        type_name, _, meta = self._topics[topic]
        if type_name not in self._schemas:
            self._schemas[type_name] = self._writer.register_schema(
                type_name, "ros2msg", msg_definition(type_name).encode())
        self._channels[topic] = self._writer.register_channel(topic, "cdr",
                                                              self._schemas[type_name], meta)

    def add_topic(self, topic: str, type_name: str, latched: bool = False,
                  qos: list[dict] | None = None, type_hash: str = "") -> None:
        """Declare ``topic`` carrying ``type_name`` (``pkg/msg/Type``) before writing to it.

        :param latched: the topic is transient local (players should re-offer it that way).
        :param qos: the QoS profiles its publishers offer (rosbag2's dicts); by default a
            reliable one, transient local when ``latched``.
        :param type_hash: the type's RIHS01 hash as the publishers announce it (default: the
            installed type's).
        """
        if topic in self._topics:
            return
        meta = {"offered_qos_profiles": yaml.safe_dump(qos or qos_profiles(latched))}
        type_hash = type_hash or installed_type_hash(type_name)
        if type_hash:
            meta["topic_type_hash"] = type_hash
        self._topics[topic] = (type_name, latched, meta)
        self._register(topic)
        self._counts[topic] = 0

    def _add(self, topic: str, data: bytes, log_time: int) -> None:
        self._writer.add_message(self._channels[topic], log_time=log_time, data=data,
                                 publish_time=log_time, sequence=self._counts[topic])
        self._counts[topic] += 1
        self._file_bytes += len(data) + 31  # the record's own fields

    def write(self, topic: str, data: bytes, log_time_ns: int | None = None) -> None:
        """Append one serialized CDR message (in the next file when the open one is full)."""
        now = time.time_ns() if log_time_ns is None else log_time_ns
        if self._topics[topic][1]:
            self._latest_latched[topic] = (now, data)
        self._add(topic, data, now)
        if ((self.max_file_bytes and self._file_bytes >= self.max_file_bytes)
                or (self.max_file_seconds
                    and time.monotonic() - self._file_start >= self.max_file_seconds)):
            self.split()
        else:
            self.maybe_flush()

    def split(self) -> Path:
        """Finish the open file and continue in the next one; returns the finished file."""
        done = self.file_path
        self._writer.finish()
        self._file.close()
        self._open_file()
        return done

    def maybe_flush(self) -> None:
        """Flush the open chunk to disk when ``flush_period`` has passed since the last flush."""
        if time.monotonic() - self._last_flush >= self.flush_period:
            self.flush()

    def flush(self) -> None:
        self._writer.flush()
        self._file.flush()
        os.fsync(self._file.fileno())
        self._last_flush = time.monotonic()

    @property
    def message_count(self) -> int:
        return sum(self._counts.values())

    def close(self) -> Path:
        """Write the index and summary, then ``metadata.yaml``; returns the bag directory."""
        if not self.closed:
            self._writer.finish()
            self._file.close()
            self.closed = True
            write_metadata(self.path)
        return self.path


@dataclass(frozen=True)
class TopicFilter:
    """Which discovered topics a recorder takes, as ``ros2 bag record`` chooses them: every
    topic (``-a``), the ones named, and the ones a regular expression finds (``-e``, searched
    anywhere in the full name), less those the exclude expression finds (``-x``)."""

    topics: frozenset[str] = frozenset()
    """Full topic names."""
    regex: str = ""
    exclude_regex: str = ""
    all_topics: bool = False

    def __post_init__(self) -> None:
        for name in ("regex", "exclude_regex"):
            try:
                re.compile(getattr(self, name))
            except re.error as e:
                raise BagError(f"{name} {getattr(self, name)!r} is not a regular expression: "
                               f"{e}") from None

    def takes(self, topic: str) -> bool:
        if self.exclude_regex and re.search(self.exclude_regex, topic):
            return False
        return (self.all_topics or topic in self.topics
                or bool(self.regex and re.search(self.regex, topic)))


@dataclass(frozen=True)
class BagMessage:
    topic: str
    type_name: str
    log_time_ns: int
    data: bytes
    """Serialized CDR."""
    schema_text: str


MCAP_MAGIC = b"\x89MCAP0\r\n"


def _check_mcap(file: Path) -> Path:
    if not file.is_file():
        raise BagError(f"{file} does not exist")
    with open(file, "rb") as f:
        magic = f.read(8)
    if magic != MCAP_MAGIC:
        raise BagError(f"{file} is not an MCAP bag (its first bytes are {magic[:8]!r})")
    return file


def _metadata(bag_dir: Path) -> dict | None:
    meta = bag_dir / "metadata.yaml"
    if not meta.is_file():
        return None
    try:
        return (yaml.safe_load(meta.read_text()) or {})["rosbag2_bagfile_information"]
    except (yaml.YAMLError, KeyError, TypeError) as e:
        raise BagError(f"{meta} is not rosbag2 metadata ({type(e).__name__}: {e})") from None


def mcap_files(path: str | Path) -> list[Path]:
    """The ``.mcap`` files of a bag, in recording order: a bag directory's files as its
    ``metadata.yaml`` lists them (rosbag2 splits long recordings into several), else every
    ``.mcap`` in it by name; or the one file given."""
    path = Path(path)
    if not path.is_dir():
        if not path.exists():
            raise BagError(f"{path} does not exist")
        return [_check_mcap(path)]
    meta = _metadata(path)
    listed = (meta or {}).get("relative_file_paths") or []
    if listed:
        missing = [name for name in listed if not (path / name).is_file()]
        if missing:
            raise BagError(f"{path}: metadata.yaml lists {missing}, which are not in the bag")
        unlisted = sorted({f.name for f in path.glob("*.mcap")} - set(listed))
        if unlisted:
            raise BagError(f"{path}: {unlisted} are in the bag but not in metadata.yaml; "
                           f"`lexpol bag repair {path}` rewrites it")
        return [_check_mcap(path / name) for name in listed]
    files = _by_split_index(path.glob("*.mcap"))
    if not files:
        raise BagError(f"{path} is not a bag: no .mcap file in it")
    return [_check_mcap(f) for f in files]


def _by_split_index(files) -> list[Path]:
    """Files in rosbag2's split order: by the number ending the stem, then by name."""
    def key(f: Path) -> tuple:
        m = re.search(r"(\d+)$", f.stem)
        return (f.stem[:m.start()] if m else f.stem, int(m.group(1)) if m else -1, f.name)
    return sorted(files, key=key)


def _file_messages(file: Path, topics: set[str] | None, bag: Path) -> Iterator[BagMessage]:
    from mcap.reader import make_reader

    with open(file, "rb") as f:
        try:
            reader = make_reader(f)
            for schema, channel, message in reader.iter_messages(
                    topics=list(topics) if topics else None, log_time_order=True):
                yield BagMessage(channel.topic, schema.name if schema else "", message.log_time,
                                 message.data, schema.data.decode() if schema else "")
        except Exception as e:  # mcap, zstd and lz4 each raise their own errors on bad bytes
            raise BagError(f"{file} is truncated or corrupt ({type(e).__name__}: {e}); "
                           f"`lexpol bag repair {bag}` recovers what was flushed") from None


def read_messages(path: str | Path, topics: set[str] | None = None) -> Iterator[BagMessage]:
    """Messages of a bag (directory or .mcap), every file of it, in log-time order.

    Raises :class:`BagError` for a missing, non-MCAP, truncated or corrupt file, with a hint to
    ``lexpol bag repair`` where a repair can help.
    """
    import heapq

    files = mcap_files(path)
    yield from heapq.merge(*(_file_messages(f, topics, Path(path)) for f in files),
                           key=lambda m: m.log_time_ns)


def _summarise(file: Path) -> dict:
    """Per-topic counts, types and time range, read from the file's summary."""
    from mcap.reader import make_reader

    with open(file, "rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None:
        raise BagError(f"{file} has no summary (was the recorder killed?): run `lexpol bag repair`")
    counts = summary.statistics.channel_message_counts if summary.statistics else {}
    topics = {}
    for cid, ch in summary.channels.items():
        schema = summary.schemas.get(ch.schema_id)
        qos = yaml.safe_load(ch.metadata.get("offered_qos_profiles", "") or "[]") or []
        topics[ch.topic] = {"type": schema.name if schema else "", "count": counts.get(cid, 0),
                            "qos": qos, "type_hash": ch.metadata.get("topic_type_hash", "")}
    stats = summary.statistics
    return {"topics": topics, "start": stats.message_start_time if stats else 0,
            "end": stats.message_end_time if stats else 0,
            "count": stats.message_count if stats else 0}


def _combine(parts: list[dict]) -> dict:
    """One summary (:func:`_summarise`'s shape) for several files of one bag."""
    topics: dict[str, dict] = {}
    for part in parts:
        for name, t in part["topics"].items():
            topics.setdefault(name, {**t, "count": 0})["count"] += t["count"]
    return {"topics": topics, "start": min(p["start"] for p in parts),
            "end": max(p["end"] for p in parts), "count": sum(p["count"] for p in parts)}


def write_metadata(bag_dir: str | Path) -> Path:
    """Write rosbag2's ``metadata.yaml`` for the bag's .mcap files (all of them, in split
    order: ``bag_0.mcap``, ``bag_1.mcap``, ..., ``bag_10.mcap``)."""
    bag_dir = Path(bag_dir)
    files = _by_split_index(bag_dir.glob("*.mcap"))
    if not files:
        raise BagError(f"{bag_dir} is not a bag: no .mcap file in it")
    parts = [_summarise(_check_mcap(f)) for f in files]
    whole = _combine(parts)
    topics, start, end = whole["topics"], whole["start"], whole["end"]
    info = {"rosbag2_bagfile_information": {
        "version": 9,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": max(0, end - start)},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": whole["count"],
        "topics_with_message_count": [
            {"topic_metadata": {"name": name, "type": t["type"], "serialization_format": "cdr",
                                "offered_qos_profiles": t["qos"],
                                "type_description_hash": t.get("type_hash", "")},
             "message_count": t["count"]}
            for name, t in sorted(topics.items())],
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [f.name for f in files],
        "files": [{"path": f.name, "starting_time": {"nanoseconds_since_epoch": p["start"]},
                   "duration": {"nanoseconds": max(0, p["end"] - p["start"])},
                   "message_count": p["count"]} for f, p in zip(files, parts, strict=True)],
        "custom_data": {},
        "ros_distro": "jazzy",
    }}
    out = bag_dir / "metadata.yaml"
    out.write_text(yaml.safe_dump(info, sort_keys=False))
    return out


def bag_info(path: str | Path) -> dict:
    """Topics with types and counts, message count, time range and files of a bag.

    A bag directory is described by its ``metadata.yaml``, as ``ros2 bag info`` does; without one
    (or for a single ``.mcap`` file) by the summaries of its files.
    """
    path = Path(path)
    meta = _metadata(path) if path.is_dir() else None
    if meta is not None:
        files = mcap_files(path)
        start = int(meta.get("starting_time", {}).get("nanoseconds_since_epoch", 0))
        topics = {}
        for entry in meta.get("topics_with_message_count", []):
            t = entry["topic_metadata"]
            qos = t.get("offered_qos_profiles", [])
            topics[t["name"]] = {"type": t["type"], "count": int(entry["message_count"]),
                                 "qos": yaml.safe_load(qos) if isinstance(qos, str) else qos}
        return {"topics": topics, "start": start,
                "end": start + int(meta.get("duration", {}).get("nanoseconds", 0)),
                "count": int(meta.get("message_count", 0)), "files": [f.name for f in files],
                "source": "metadata.yaml"}
    files = mcap_files(path)
    return _combine([_summarise(f) for f in files]) | {"files": [f.name for f in files],
                                                        "source": "mcap summaries"}


@dataclass(frozen=True)
class RepairReport:
    messages: int
    topics: dict[str, int]
    lost_tail_bytes: int
    """Bytes after the last readable record (an unflushed or half-written chunk)."""


def repair(bag_dir: str | Path) -> RepairReport:
    """Rebuild a bag whose recorder died: every file without a summary (the one open at the
    crash) keeps each readable record and gets its index and summary again (the original is
    kept as ``*.mcap.orig``); then ``metadata.yaml`` is rewritten for all files."""
    bag_dir = Path(bag_dir)
    files = _by_split_index(bag_dir.glob("*.mcap"))
    if not files:
        raise BagError(f"{bag_dir} is not a bag: no .mcap file in it")
    counts: dict[str, int] = {}
    lost = 0
    for file in files:
        part, torn = _counts_rebuilding_if_torn(file)
        lost += torn
        for topic, n in part.items():
            counts[topic] = counts.get(topic, 0) + n
    if not sum(counts.values()):
        raise BagError(f"{bag_dir}: no readable message to recover")
    write_metadata(bag_dir)
    return RepairReport(sum(counts.values()), counts, lost)


def _counts_rebuilding_if_torn(file: Path) -> tuple[dict[str, int], int]:
    """Messages per topic of ``file`` and the bytes lost: from its summary, or, when it has
    none (the file a writer had open when it died), after rebuilding it with :func:`_rebuild`."""
    try:
        topics = _summarise(_check_mcap(file))["topics"]
    except Exception:  # no summary (mcap, zstd and lz4 each raise their own errors)
        return _rebuild(file)
    return {name: t["count"] for name, t in topics.items()}, 0


def _rebuild(file: Path) -> tuple[dict[str, int], int]:
    """Rewrite ``file`` from its readable records; per-topic counts and the bytes lost."""
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader
    from mcap.writer import CompressionType, Writer

    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    messages: list[Message] = []
    size = file.stat().st_size
    read_upto = 0
    with open(file, "rb") as f:
        reader = StreamReader(f, skip_magic=False, emit_chunks=False)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    messages.append(record)
                read_upto = f.tell()
        except Exception:  # the torn tail (mcap, zstd or lz4 error)
            pass
    tmp = file.with_suffix(".mcap.tmp")
    counts: dict[str, int] = {}
    with open(tmp, "wb") as out:
        w = Writer(out, compression=CompressionType.ZSTD)
        w.start(profile="ros2", library="lexpol repair")
        schema_ids = {sid: w.register_schema(s.name, s.encoding, s.data)
                      for sid, s in schemas.items()}
        channel_ids = {cid: w.register_channel(c.topic, c.message_encoding,
                                               schema_ids.get(c.schema_id, 0), c.metadata)
                       for cid, c in channels.items()}
        for m in sorted(messages, key=lambda m: m.log_time):
            if m.channel_id not in channel_ids:
                continue
            w.add_message(channel_ids[m.channel_id], log_time=m.log_time, data=m.data,
                          publish_time=m.publish_time, sequence=m.sequence)
            topic = channels[m.channel_id].topic
            counts[topic] = counts.get(topic, 0) + 1
        w.finish()
    file.rename(file.with_suffix(".mcap.orig"))
    tmp.rename(file)
    return counts, max(0, size - read_upto)
