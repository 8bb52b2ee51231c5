"""Reading a model file into a YAML node tree, with every failure a located error.

The text must be UTF-8; tags are refused (model files are plain data, and PyYAML's
constructors fail on tagged values of the wrong form); nesting, scalar sizes and the size
of the tree with aliases expanded are bounded while composing, before anything reads it.

libyaml's composer (PyYAML's C extension) reads a file when its tree is certainly the one
the guarded pure-Python composer gives: no tag or byte-order mark, every character
printable, libyaml's parse without error and every limit kept. Anything else is read again
by the guarded composer, which says what is wrong; so the errors, and the tree, are the
same either way. At 5000 equations the pure-Python composer took half of the reading.
"""
from __future__ import annotations

from pathlib import Path

import yaml
from yaml.events import Event, ScalarEvent
from yaml.nodes import Node, ScalarNode, SequenceNode

from dynco.dsl.limits import (MAX_EXPANDED_SIZE, MAX_FILE_BYTES, MAX_NESTING, MAX_NUMBER_CHARS,
                              MAX_SCALAR_CHARS)
from dynco.dsl.source import DyncoError, SourceLoc

_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


_READ_HINTS = {PermissionError: "give yourself read permission (chmod u+r FILE)",
               IsADirectoryError: "give the path of a model file, not of a folder"}


def compose_file(path: Path) -> Node | None:
    """The node tree of the YAML file at `path` (None for an empty file)."""
    try:
        with path.open("rb") as file:
            data = file.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError as exc:
        raise DyncoError(f"cannot read model file: {exc}", SourceLoc(str(path))) from None
    except OSError as exc:  # there, but not readable (permissions, a folder): like bad bytes
        raise DyncoError(f"cannot read model file: {exc.strerror}", SourceLoc(str(path), 1, 1),
                         _READ_HINTS.get(type(exc))) from None
    if len(data) > MAX_FILE_BYTES:
        raise DyncoError(f"the file has more than {MAX_FILE_BYTES} bytes, the limit for a "
                         "model file", SourceLoc(str(path), 1, 1),
                         "split it into component model files")
    return _compose(_decode(data, str(path)), str(path))


def _decode(data: bytes, file: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        good = data[:exc.start].decode("utf-8")
        raise DyncoError(f"the file is not valid UTF-8: byte 0x{data[exc.start]:02x} here is "
                         f"not part of a character ({exc.reason})",
                         _text_loc(file, good, len(good)), "save the file as UTF-8") from None


def _text_loc(file: str, text: str, index: int) -> SourceLoc:
    """The line and column of character `index` of `text`."""
    line_start = text.rfind("\n", 0, index) + 1
    return SourceLoc(file, text.count("\n", 0, index) + 1, index - line_start + 1)


def _compose(text: str, file: str) -> Node | None:
    certain, root = _compose_quickly(text)
    return root if certain else _compose_guarded(text, file)


def _compose_guarded(text: str, file: str) -> Node | None:
    loader = None
    try:
        loader = _GuardedLoader(text, file)
        return loader.get_single_node()
    except yaml.reader.ReaderError as exc:
        raise DyncoError(f"character U+{exc.character:04X} is not allowed in a YAML file",
                         _text_loc(file, text, exc.position),
                         "remove control characters; tabs and line breaks are fine") from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = SourceLoc(file, mark.line + 1, mark.column + 1) if mark else SourceLoc(file, 1, 1)
        raise DyncoError(f"YAML syntax error: {exc.problem or exc.context}", loc,
                         "check indentation, colons and quoting around this place") from None
    finally:
        if loader is not None:
            loader.dispose()


_RESOLVERS = {first: [(tag, regexp) for tag, regexp in resolvers if tag != _TIMESTAMP]
              for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
"""SafeLoader's implicit types without timestamps: dates stay strings."""


class _GuardedLoader(yaml.SafeLoader):
    """SafeLoader's composer with limits; dates stay strings instead of timestamps."""

    yaml_implicit_resolvers = _RESOLVERS

    def __init__(self, text: str, file: str) -> None:
        super().__init__(text)
        self.file = file
        self.depth = 0
        self.sizes: dict[int, int] = {}

    def loc(self, item: Event | Node) -> SourceLoc:
        return SourceLoc(self.file, item.start_mark.line + 1, item.start_mark.column + 1)

    def compose_node(self, parent: Node | None, index: object) -> Node:
        event = self.peek_event()
        self.check_event_limits(event)
        self.depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self.depth -= 1
        self.weigh(node)
        return node

    def check_event_limits(self, event: Event) -> None:
        if getattr(event, "tag", None) is not None:
            raise DyncoError(f"YAML tags such as {event.tag!r} are not allowed in a model file",
                             self.loc(event), "model files are plain data: remove the tag, "
                             "and quote a value that must stay text")
        if self.depth >= MAX_NESTING:
            raise DyncoError(f"lists and mappings are nested more than {MAX_NESTING} deep",
                             self.loc(event), "a model file needs only a few levels")
        if isinstance(event, ScalarEvent) and len(event.value) > MAX_SCALAR_CHARS:
            raise DyncoError(f"this value has {len(event.value)} characters; a value may have "
                             f"at most {MAX_SCALAR_CHARS}", self.loc(event))

    def weigh(self, node: Node) -> None:
        """Record the size of `node` with aliases expanded; refuse a tree that is too big."""
        if id(node) in self.sizes:
            return
        if isinstance(node, ScalarNode):
            if node.tag in _NUMBER_TAGS and len(node.value) > MAX_NUMBER_CHARS:
                raise DyncoError(f"this number has {len(node.value)} characters; a number may "
                                 f"have at most {MAX_NUMBER_CHARS}", self.loc(node),
                                 "a double holds about 17 significant digits")
            size = len(node.value) + 1
        elif isinstance(node, SequenceNode):
            size = 1 + sum(self.sizes[id(item)] for item in node.value)
        else:
            size = 1 + sum(self.sizes[id(k)] + self.sizes[id(v)] for k, v in node.value)
        if size > MAX_EXPANDED_SIZE:
            raise DyncoError(f"with its aliases expanded, this value holds more than "
                             f"{MAX_EXPANDED_SIZE} characters, the limit for a model file",
                             self.loc(node), "write the values out instead of multiplying "
                             "them with anchors (&) and aliases (*)")
        self.sizes[id(node)] = size


_LIBYAML = getattr(yaml, "CSafeLoader", None) if yaml.__with_libyaml__ else None


def _compose_quickly(text: str) -> tuple[bool, Node | None]:
    """(True, libyaml's tree) when it is certainly the guarded composer's, else (False,
    None)."""
    if _LIBYAML is None or "!" in text or text.startswith("\ufeff") or \
            yaml.reader.Reader.NON_PRINTABLE.search(text):
        return False, None
    loader = _LIBYAML(text)
    loader.yaml_implicit_resolvers = _RESOLVERS
    try:
        root = loader.get_single_node()
    except yaml.YAMLError:
        return False, None
    finally:
        loader.dispose()
    return (True, root) if root is None or _Weigher().keeps_limits(root, 0) else (False, None)


class _Weigher:
    """The guarded composer's limits checked on a composed tree, each shared (aliased) node
    weighed once; plain scalars' style made None, as the pure-Python composer leaves it."""

    def __init__(self) -> None:
        self.sizes: dict[int, int] = {}
        self.open: set[int] = set()

    def keeps_limits(self, node: Node, depth: int) -> bool:
        key = id(node)
        if depth >= MAX_NESTING or key in self.open:  # too deep, or an alias inside itself
            return False
        if key in self.sizes:
            return True
        if isinstance(node, ScalarNode):
            if len(node.value) > MAX_SCALAR_CHARS or \
                    node.tag in _NUMBER_TAGS and len(node.value) > MAX_NUMBER_CHARS:
                return False
            node.style = node.style or None
            size = len(node.value) + 1
        else:
            children = node.value if isinstance(node, SequenceNode) else \
                [item for pair in node.value for item in pair]
            self.open.add(key)
            if not all(self.keeps_limits(child, depth + 1) for child in children):
                return False
            self.open.discard(key)
            size = 1 + sum(self.sizes[id(child)] for child in children)
        self.sizes[key] = size
        return size <= MAX_EXPANDED_SIZE
