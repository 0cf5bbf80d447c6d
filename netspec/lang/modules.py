"""Module files and model folders: found inside the network's tree, read and parsed once.

Contract:
  * `Roots.of(network_file)` are the folders a network may read from: the network file's
    folder (and, in the netspec project layout, the folder that holds its `networks/` folder,
    where `models/` sits), each folder of the `NETSPEC_PATH` environment variable, and
    netspec's shipped data. `Roots.find(base, written)` resolves a path a file names: relative
    to that file, else (for a relative path) under each search folder (NETSPEC_PATH, then the
    shipped networks); a path that resolves outside every root is refused and never read, and
    its contents are never echoed;
  * `ModuleLoader.definitions(body, node, file, diag)` returns, for every module a body
    declares under `modules:`, a `ModuleDef` (the module's spec, its source tree for
    positions, its file and an identity key for cycle detection), or None for a module that
    could not be loaded (reported once, at the `file:` that names it; its instances are then
    skipped silently). Inline modules are their own definition. A file is loaded and parsed
    once however often it is named.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .. import shipped
from ..diagnostics import Collector, NetspecError
from .parse import parse_document
from .source import Node, load_file
from .spec import ModuleDecl, ModuleSpec


@dataclass
class ModuleDef:
    name: str
    body: ModuleSpec | ModuleDecl
    node: Node
    file: str
    key: str  # identity for cycle detection


def _resolved(path: Path) -> Path | None:
    try:
        return path.resolve()
    except (OSError, RuntimeError, ValueError):  # a symlink loop, a name too long
        return None


@dataclass(frozen=True)
class Roots:
    roots: tuple[Path, ...]
    search: tuple[Path, ...]

    @classmethod
    def of(cls, network_file: str) -> Roots:
        top = _resolved(Path(network_file).parent) or Path.cwd()
        roots = [top]
        if top.name == "networks":  # the project layout: networks/ beside models/
            roots.append(top.parent)
        path = [Path(p) for p in os.environ.get("NETSPEC_PATH", "").split(os.pathsep) if p]
        search = [r for r in (_resolved(p) for p in path) if r is not None]
        try:
            data = shipped.data_dir().resolve()
            search.append(data / "networks")
            roots.append(data)
        except FileNotFoundError:
            pass
        return cls(tuple(roots + search), tuple(search))

    def inside(self, path: Path) -> bool:
        return any(path == r or path.is_relative_to(r) for r in self.roots)

    def find(self, base: Path, written: str) -> tuple[Path | None, str | None]:
        """(path, None) for an allowed existing path, or (None, why) for a refused one."""
        first = _resolved(base / written)
        if first is None:
            return None, "it cannot be resolved (a symlink loop?)"
        if first.exists() and self.inside(first):
            return first, None
        if not Path(written).is_absolute():
            for root in self.search:
                candidate = _resolved(root / written)
                if candidate is not None and candidate.exists() and self.inside(candidate):
                    return candidate, None
        if first.exists():
            return None, ("it lies outside the network's folder tree; put it there, or add "
                          "its folder to NETSPEC_PATH")
        return None, None


@dataclass
class ModuleLoader:
    roots: Roots
    loaded: dict[str, tuple[ModuleSpec, Node] | None] = field(default_factory=dict)

    def definitions(self, body: Any, node: Node, file: str, diag: Collector
                    ) -> dict[str, ModuleDef | None]:
        defs: dict[str, ModuleDef | None] = {}
        for name, decl in body.modules.items():
            decl_node = node.value["modules"].value[name]
            if decl.file is None:
                defs[name] = ModuleDef(name, decl, decl_node, file, f"{file}#{name}")
                continue
            span = decl_node.at(("file",))[0]
            path, why = self.roots.find(Path(file).parent, decl.file)
            if path is None:
                if why is None:
                    diag.error("module-not-found", f"module file {decl.file!r} not found "
                               f"(looked beside {Path(file).name} and on the search path)", span)
                else:
                    diag.error("module-outside", f"module file {decl.file!r} refused: {why}",
                               span)
                defs[name] = None
                continue
            key = str(path)
            if key not in self.loaded:
                self.loaded[key] = self._load(path, decl.file, span, diag)
            entry = self.loaded[key]
            defs[name] = None if entry is None else ModuleDef(name, entry[0], entry[1],
                                                              str(path), key)
        return defs

    @staticmethod
    def _load(path: Path, written: str, span, diag: Collector):
        try:
            mnode = load_file(path)
            mspec = parse_document(mnode)
        except NetspecError as exc:
            if any(d.code == "file-not-found" for d in exc.diagnostics):
                diag.error("module-not-found", f"module file {written!r} not found (looked for "
                           f"{path})", span)
            else:
                diag.extend(exc.diagnostics)
            return None
        if not isinstance(mspec, ModuleSpec):
            diag.error("not-a-module", f"{written!r} is a network file, not a module file (a "
                       "module file has 'module: NAME')", span)
            return None
        return mspec, mnode
