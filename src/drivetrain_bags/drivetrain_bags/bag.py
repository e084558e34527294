"""rosbag2 bags (metadata.yaml + .mcap) of the graph: writing with rosbags, reading with recovery.

Writing: ``BagWriter`` registers the project's message definitions (from the installed .msg files) next to
the standard Jazzy types, so every bag carries its own schemas (what Foxglove and the mcap readers need).
Optional zstd chunk compression is applied when the bag is closed, by rewriting the .mcap with the mcap
library (rosbags 0.11 writes uncompressed chunks); metadata.yaml stays valid.

Reading: ``read_messages`` yields deserialised messages in log-time order. A healthy bag is read with
rosbags' AnyReader; a bag without metadata.yaml, or whose .mcap is truncated (a writer killed mid-run) or
has a corrupted chunk, is read record by record with the mcap stream reader, as far as it goes, and the
problem is reported in ``BagReport.problems`` instead of raising.
"""
from __future__ import annotations

import glob
import os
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
    """Every message of the bag at ``path`` (a bag directory or an .mcap file) that can be recovered."""
    path = Path(path)
    if not path.exists():
        raise BagError(f"{path}: no such bag")
    mcaps = [path] if path.is_file() else sorted(path.glob("*.mcap"))
    if not mcaps:
        raise BagError(f"{path}: neither a .mcap file nor a directory holding one")
    if path.is_dir() and (path / "metadata.yaml").exists():
        try:
            yield from _read_with_rosbags(path, report)
            return
        except Exception as error:  # noqa: BLE001  any reader failure: fall back to record-by-record
            report.problems.append(f"the bag cannot be read whole ({type(error).__name__}: {error}); "
                                   "recovering what its .mcap holds")
    elif path.is_dir():
        report.problems.append("no metadata.yaml (the writer did not close the bag); reading the .mcap directly")
    for mcap in mcaps:
        yield from _read_mcap_stream(mcap, report)


def _read_with_rosbags(path: Path, report: BagReport) -> Iterator[BagMessage]:
    from rosbags.highlevel import AnyReader

    messages = []
    with AnyReader([path], default_typestore=project_typestore()) as reader:
        report.topics = {c.topic: c.msgtype for c in reader.connections}
        for connection, timestamp, raw in reader.messages():
            messages.append(BagMessage(connection.topic, connection.msgtype, timestamp,
                                       reader.deserialize(raw, connection.msgtype)))
    # read fully before yielding: a corrupted chunk then fails here, before anything was handed out
    for message in messages:
        report.messages += 1
        yield message


def _read_mcap_stream(mcap: Path, report: BagReport) -> Iterator[BagMessage]:
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader

    typestore = project_typestore()
    schemas, channels = {}, {}
    with open(mcap, "rb") as stream:
        reader = StreamReader(stream, skip_magic=False)
        try:
            for record in reader.records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    msgtype = schemas[record.schema_id].name
                    channels[record.id] = (record.topic, msgtype)
                    report.topics[record.topic] = msgtype
                elif isinstance(record, Message) and record.channel_id in channels:
                    topic, msgtype = channels[record.channel_id]
                    try:
                        message = typestore.deserialize_cdr(record.data, msgtype)
                    except Exception as error:  # noqa: BLE001
                        report.problems.append(f"undecodable {topic} message at {record.log_time} ns: {error}")
                        continue
                    report.messages += 1
                    yield BagMessage(topic, msgtype, record.log_time, message)
        except Exception as error:  # noqa: BLE001  truncated file, bad CRC, garbage: stop where it breaks
            report.problems.append(f"{mcap.name} ends or breaks after {report.messages} messages "
                                   f"({type(error).__name__}: {error}); the rest is lost")
