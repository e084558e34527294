"""rosbag2 bags (metadata.yaml + .mcap) of the graph: writing with rosbags, reading with recovery.

Writing: ``BagWriter`` registers the project's message definitions (from the installed .msg files) next to
the standard Jazzy types, so every bag carries its own schemas (what Foxglove and the mcap readers need).
Optional zstd chunk compression is applied when the bag is closed, by rewriting the .mcap with the mcap
library (rosbags 0.11 writes uncompressed chunks); metadata.yaml stays valid.

Reading: ``read_messages`` yields deserialised messages in log-time order. Every bag is read record by
record, so that a bag without metadata.yaml, or whose .mcap is truncated (a writer killed mid-run) or damaged,
gives what it holds: each top-level MCAP record (opcode, length, body) is parsed on its own
with the mcap library, a chunk whose CRC or contents are bad is skipped, damaged framing is passed over to the
next chunk that parses, and what was skipped or lost (also against metadata.yaml's message counts) is reported
in ``BagReport.problems`` instead of raising.
"""
from __future__ import annotations

import glob
import io
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

from ament_index_python.packages import get_package_share_directory
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore


class BagError(Exception):
    """A bag that cannot be read at all; the message says why."""


def project_typestore():
    """Jazzy's standard types plus drivetrain_interfaces, from the installed .msg files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    share = get_package_share_directory("drivetrain_interfaces")
    types = {}
    for path in sorted(glob.glob(os.path.join(share, "msg", "*.msg"))):
        name = f"drivetrain_interfaces/msg/{Path(path).stem}"
        types.update(get_types_from_msg(Path(path).read_text(), name))
    store.register(types)
    return store


class BagWriter:
    def __init__(self, path: str | Path, compression: str = "none"):
        if compression not in ("none", "zstd"):
            raise ValueError(f"compression must be 'none' or 'zstd', got {compression!r}")
        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f"{self.path} exists: a bag is written into a new directory")
        self.compression = compression
        self.typestore = project_typestore()
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections = {}
        self.counts: dict[str, int] = {}

    def write(self, topic: str, msgtype: str, log_time_ns: int, cdr: bytes) -> None:
        if topic not in self._connections:
            self._connections[topic] = self._writer.add_connection(topic, msgtype, typestore=self.typestore)
            self.counts[topic] = 0
        self._writer.write(self._connections[topic], int(log_time_ns), bytes(cdr))
        self.counts[topic] += 1

    def close(self) -> None:
        self._writer.close()
        if self.compression == "zstd":
            _compress_chunks(next(self.path.glob("*.mcap")))


def _compress_chunks(mcap_path: Path) -> None:
    from mcap.reader import make_reader
    from mcap.writer import CompressionType, Writer as McapWriter

    tmp = mcap_path.with_suffix(".mcap.tmp")
    with open(mcap_path, "rb") as source, open(tmp, "wb") as target:
        reader = make_reader(source)
        header = reader.get_header()
        writer = McapWriter(target, compression=CompressionType.ZSTD)
        writer.start(profile=header.profile, library=header.library)
        schemas, channels = {}, {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if schema.id not in schemas:
                schemas[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channels:
                channels[channel.id] = writer.register_channel(channel.topic, channel.message_encoding,
                                                               schemas[schema.id], channel.metadata)
            writer.add_message(channels[channel.id], message.log_time, message.data, message.publish_time,
                               message.sequence)
        writer.finish()
    tmp.replace(mcap_path)


@dataclass
class BagReport:
    path: str
    messages: int = 0
    problems: list[str] = field(default_factory=list)
    topics: dict[str, str] = field(default_factory=dict)  # topic -> message type


@dataclass(frozen=True)
class BagMessage:
    topic: str
    msgtype: str
    log_time_ns: int
    message: object  # deserialised, with the fields of the ROS message


def read_messages(path: str | Path, report: BagReport) -> Iterator[BagMessage]:
    """Every message of the bag at ``path`` (a bag directory or an .mcap file) that can be recovered, in
    log-time order (file order among equal log times)."""
    path = Path(path)
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    mcaps = [path] if path.is_file() else sorted(path.glob("*.mcap"))
    if not mcaps:
        raise BagError(f"{path}: neither a .mcap file nor a directory holding one")
    listed = {}
    if path.is_dir() and (path / "metadata.yaml").exists():
        listed = _listed_counts(path / "metadata.yaml", report)
    elif path.is_dir():
        report.problems.append("no metadata.yaml (the writer did not close the bag); reading the .mcap directly")
    messages = [message for mcap in mcaps for message in _read_mcap_stream(mcap, report)]
    messages.sort(key=lambda m: m.log_time_ns)
    for topic, count in sorted(listed.items()):
        read = sum(1 for m in messages if m.topic == topic)
        if read < count:
            report.problems.append(f"{topic}: {count - read} of the {count} messages metadata.yaml lists are lost")
    yield from messages


def listed_counts(metadata: Path) -> dict[str, int]:
    """Messages per topic as the bag's ``metadata.yaml`` lists them (whatever is malformed raises)."""
    import yaml

    info = yaml.safe_load(metadata.read_text())["rosbag2_bagfile_information"]
    return {t["topic_metadata"]["name"]: int(t["message_count"]) for t in info["topics_with_message_count"]}


def _listed_counts(metadata: Path, report: BagReport) -> dict[str, int]:
    """``listed_counts``; {} (and a problem) when it cannot be read."""
    try:
        return listed_counts(metadata)
    except Exception as error:  # noqa: BLE001  any malformed metadata: the .mcap is read all the same
        report.problems.append(f"metadata.yaml unreadable ({type(error).__name__}: {error}); reading the .mcap")
        return {}


MCAP_MAGIC = b"\x89MCAP0\r\n"
RECORD_HEAD = 9  # opcode (1 byte) and body length (uint64)


def _read_mcap_stream(mcap: Path, report: BagReport) -> Iterator[BagMessage]:
    """The messages of one .mcap, decoded with the definitions the bag carries (a bag recorded with an
    older definition of a project message reads as it was written)."""
    from mcap.records import Channel, Message, Schema

    typestore = get_typestore(Stores.ROS2_JAZZY)
    schemas, channels, orphans = {}, {}, []
    undecodable: dict[str, list] = {}  # topic -> [count, first error]

    def decoded(record) -> BagMessage | None:
        topic, msgtype = channels[record.channel_id]
        try:
            message = typestore.deserialize_cdr(record.data, msgtype)
        except Exception as error:  # noqa: BLE001  any decoding failure of one message
            undecodable.setdefault(topic, [0, f"at {record.log_time} ns: {error}"])[0] += 1
            return None
        report.messages += 1
        return BagMessage(topic, msgtype, record.log_time, message)

    for record in _recovered_records(mcap, report):
        if isinstance(record, Schema):
            schemas[record.id] = record
            _register_schema(typestore, record, report)
        elif isinstance(record, Channel) and record.schema_id in schemas:
            msgtype = schemas[record.schema_id].name
            channels[record.id] = (record.topic, msgtype)
            report.topics[record.topic] = msgtype
        elif isinstance(record, Message):
            if record.channel_id not in channels:
                orphans.append(record)  # its channel may come later (the summary repeats every channel)
                continue
            message = decoded(record)
            if message is not None:
                yield message
    unknown = 0
    for record in orphans:
        if record.channel_id in channels:
            message = decoded(record)
            if message is not None:
                yield message
        else:
            unknown += 1
    if unknown:
        report.problems.append(f"{unknown} messages of channels whose definition was lost")
    for topic, (count, first) in sorted(undecodable.items()):
        report.problems.append(f"{count} undecodable {topic} messages (the first {first})")


def _register_schema(typestore, schema, report: BagReport) -> None:
    """Add a ros2msg schema's project types to ``typestore``; the standard types are Jazzy's already."""
    if schema.encoding != "ros2msg":
        report.problems.append(f"schema {schema.name} is {schema.encoding!r}, not ros2msg: its messages are skipped")
        return
    try:
        types = types_from_ros2msg(schema.name, schema.data.decode(errors="replace"))
    except Exception as error:  # noqa: BLE001  a garbled definition: its messages will not decode
        report.problems.append(f"schema {schema.name} unreadable ({type(error).__name__}: {error})")
        return
    typestore.register({name: fields for name, fields in types.items() if name not in typestore.fielddefs})


def types_from_ros2msg(name: str, text: str) -> dict:
    """The rosbags types a ros2msg schema defines (the message and every dependency it carries), as an MCAP
    file or a Foxglove channel advertises it: definitions separated by lines of ``=`` and ``MSG: <type>``."""
    types = {}
    for i, part in enumerate(re.split(r"^=+\s*$", text, flags=re.MULTILINE)):
        if i == 0:
            part_name, definition = name, part
        else:
            head, _, definition = part.strip("\n").partition("\n")
            part_name = head.removeprefix("MSG: ").strip()
            part_name = part_name if "/msg/" in part_name else part_name.replace("/", "/msg/", 1)
        types.update(get_types_from_msg(definition, part_name))
    return types


def _recovered_records(mcap: Path, report: BagReport):
    """The .mcap's records (a chunk's records in its place), skipping what cannot be parsed."""
    from mcap.opcode import Opcode
    from mcap.records import Chunk

    data = mcap.read_bytes()
    if not data.startswith(MCAP_MAGIC):
        report.problems.append(f"{mcap.name} does not start with the MCAP magic")
    opcodes = {int(op) for op in Opcode}
    pos, skipped_chunks, skipped_bytes = len(MCAP_MAGIC), 0, 0
    while pos + RECORD_HEAD <= len(data):
        opcode = data[pos]
        end = pos + RECORD_HEAD + int.from_bytes(data[pos + 1:pos + RECORD_HEAD], "little")
        record = _parse_record(data[pos:end]) if opcode in opcodes and end <= len(data) else None
        if record is None:
            if opcode == Opcode.CHUNK and end <= len(data):
                skipped_chunks += 1
                skipped_bytes += end - pos
                pos = end
                continue
            following = _next_chunk(data, pos + 1)
            if following is None:
                report.problems.append(f"{mcap.name} ends or breaks at byte {pos} of {len(data)} after "
                                       f"{report.messages} messages; the rest is lost")
                break
            skipped_bytes += following - pos
            pos = following
            continue
        if opcode == Opcode.FOOTER:
            break
        if isinstance(record, Chunk):
            inner, damaged = _chunk_records(record)
            skipped_bytes += damaged
            yield from inner
        else:
            yield record
        pos = end
    if skipped_chunks or skipped_bytes:
        report.problems.append(f"{mcap.name}: skipped {skipped_chunks} unreadable chunks and {skipped_bytes} damaged "
                               "bytes in all; the messages around them are read")


def _next_chunk(data: bytes, start: int) -> int | None:
    """Offset of the next chunk record at or after ``start`` whose framing holds."""
    pos = data.find(b"\x06", start)
    while pos != -1 and pos + RECORD_HEAD <= len(data):
        end = pos + RECORD_HEAD + int.from_bytes(data[pos + 1:pos + RECORD_HEAD], "little")
        if end <= len(data) and _parse_record(data[pos:end]) is not None:
            return pos
        pos = data.find(b"\x06", pos + 1)
    return None


def _parse_record(record: bytes):
    """One top-level MCAP record (a chunk unopened), its CRC checked; None when it does not parse."""
    from mcap.exceptions import EndOfFile
    from mcap.stream_reader import StreamReader

    try:
        for parsed in StreamReader(io.BytesIO(record), skip_magic=True, emit_chunks=True, validate_crcs=True).records:
            return parsed
    except EndOfFile:
        return None
    except Exception:  # noqa: BLE001  a damaged record, whatever the library makes of it
        return None
    return None


INNER = {0x03: "Schema", 0x04: "Channel", 0x05: "Message"}  # the records a chunk holds


def _chunk_records(chunk) -> tuple[list, int]:
    """A chunk's schema, channel and message records, and how many of its bytes were damaged: a record that
    does not parse is passed over to the next message record that does (and is followed by a record or the
    chunk's end), so that damage costs only the messages it covers."""
    from mcap.stream_reader import get_chunk_data_stream

    try:
        stream, length = get_chunk_data_stream(chunk, validate_crc=True)
        data = stream.read(length)
    except Exception:  # noqa: BLE001  a compressed chunk that does not decompress or fails its CRC: all lost
        return [], len(chunk.data)
    records, pos, damaged = [], 0, 0
    while pos + RECORD_HEAD <= len(data):
        parsed = _inner_record(data, pos)
        if parsed is not None:
            records.append(parsed[0])
            pos = parsed[1]
            continue
        resume = data.find(b"\x05", pos + 1)
        while resume != -1:
            parsed = _inner_record(data, resume)
            if parsed is not None and (parsed[1] == len(data) or _inner_record(data, parsed[1]) is not None):
                break
            resume = data.find(b"\x05", resume + 1)
        if resume == -1:
            damaged += len(data) - pos
            break
        damaged += resume - pos
        pos = resume
    return records, damaged


def _inner_record(data: bytes, pos: int):
    """(record, end) of the chunk record at ``pos``, or None when there is none that parses."""
    from mcap.data_stream import ReadDataStream
    from mcap.records import Channel, Message, Schema

    if pos + RECORD_HEAD > len(data) or data[pos] not in INNER:
        return None
    length = int.from_bytes(data[pos + 1:pos + RECORD_HEAD], "little")
    end = pos + RECORD_HEAD + length
    if end > len(data):
        return None
    body = ReadDataStream(io.BytesIO(data[pos + RECORD_HEAD:end]))
    try:
        record = {0x03: Schema.read, 0x04: Channel.read, 0x05: lambda s: Message.read(s, length)}[data[pos]](body)
    except Exception:  # noqa: BLE001  garbage that does not parse as the record its opcode says
        return None
    return (record, end) if body.count == length else None
