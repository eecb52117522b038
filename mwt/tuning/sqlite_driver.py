"""The worker cache's prebuilt Core statements run on SQLite's own connection.

Through SQLAlchemy's execution layer (the connection checkout, execution
context, result objects) a transaction of two statements costs about 155 us
of CPU on SQLite, warm, where ``sqlite3`` itself takes 16 us; a tuning
worker makes about seven per trial, two to three times slower still right
after a solver run. :func:`begin` runs the same statements, with the SQL
text, parameter and result conversions SQLAlchemy compiles for the engine's
dialect (``Compiled.construct_expanded_state`` and the column types'
processors), on a DBAPI connection of the engine's pool: about 35 us.
Errors are raised as SQLAlchemy raises them (``sqlalchemy.exc.DBAPIError``
and its subclasses). Other databases, and SQLite without the fast paths,
get ``engine.begin()`` itself.
"""

from __future__ import annotations

import collections
import contextlib
import functools
from collections.abc import Iterator, Sequence
from typing import Any


@contextlib.contextmanager
def begin(engine: Any) -> Iterator[Any]:
    """``engine.begin()``: a connection in a transaction, committed at the end of the
    block, rolled back if it raises; on SQLite, a :class:`DriverConnection`."""
    from mwt.tuning.worker_cache import fast_paths

    if engine.dialect.name != "sqlite" or not fast_paths():
        with engine.begin() as conn:
            yield conn
        return
    raw = engine.raw_connection()  # the pool's: its connect events, reset on return
    try:
        yield DriverConnection(raw, engine.dialect)
        raw.commit()
    except BaseException:
        with contextlib.suppress(Exception):  # the pool resets (or discards) it anyway
            raw.rollback()
        raise
    finally:
        raw.close()  # back to the pool


@contextlib.contextmanager
def connect(engine: Any) -> Iterator[Any]:
    """``engine.connect()``, for reads: on SQLite, a :class:`DriverConnection`."""
    from mwt.tuning.worker_cache import fast_paths

    if engine.dialect.name != "sqlite" or not fast_paths():
        with engine.connect() as conn:
            yield conn
        return
    raw = engine.raw_connection()
    try:
        yield DriverConnection(raw, engine.dialect)
    finally:
        raw.close()  # back to the pool, rolled back


class DriverConnection:
    """The part of ``sqlalchemy.Connection`` that the worker's cache uses, on a DBAPI
    connection: ``execute(statement, params)`` of a Core statement, one parameter
    dict or a list of them (``executemany``)."""

    def __init__(self, raw: Any, dialect: Any) -> None:
        self._raw = raw
        self._dialect = dialect

    def execute(self, statement: Any, params: Any = None) -> DriverResult:
        import sqlalchemy.exc

        many = isinstance(params, list)
        rows = params if many else [params or {}]
        compiled = _compiled(statement, self._dialect, tuple(sorted(rows[0])))
        prepared = [compiled.args(row) for row in rows]
        sql, args = prepared[0][0], [a for _, a in prepared]  # one SQL text: the same keys
        cursor = self._raw.cursor()
        try:
            if many:
                cursor.executemany(sql, args)
            else:
                cursor.execute(sql, args[0])
            fetched = cursor.fetchall() if cursor.description is not None else []
            rowcount, lastrowid = cursor.rowcount, cursor.lastrowid
        except self._dialect.loaded_dbapi.Error as e:
            raise sqlalchemy.exc.DBAPIError.instance(
                sql, args[0], e, self._dialect.loaded_dbapi.Error, dialect=self._dialect
            ) from e
        finally:
            cursor.close()
        return DriverResult([compiled.row(r) for r in fetched], rowcount, lastrowid)


class DriverResult:
    """The part of ``sqlalchemy.Result`` that the worker's cache uses."""

    def __init__(self, rows: list[Any], rowcount: int, lastrowid: int | None) -> None:
        self._rows = rows
        self.rowcount = rowcount
        self.inserted_primary_key = (lastrowid,)

    def all(self) -> list[Any]:
        return self._rows

    def __iter__(self) -> Iterator[Any]:
        return iter(self._rows)

    def first(self) -> Any:
        return self._rows[0] if self._rows else None

    def one_or_none(self) -> Any:
        if len(self._rows) > 1:
            import sqlalchemy.exc

            raise sqlalchemy.exc.MultipleResultsFound("Multiple rows were found")
        return self.first()

    def scalar_one_or_none(self) -> Any:
        row = self.one_or_none()
        return None if row is None else row[0]

    def scalar_one(self) -> Any:
        if len(self._rows) != 1:
            import sqlalchemy.exc

            raise sqlalchemy.exc.NoResultFound(f"{len(self._rows)} rows where one was required")
        return self._rows[0][0]

    def scalar(self) -> Any:
        row = self.first()
        return None if row is None else row[0]


class _Compiled:
    """A statement compiled for the dialect with the parameter keys given, as
    SQLAlchemy compiles it to execute it, and the processors of its result columns."""

    def __init__(self, statement: Any, dialect: Any, keys: tuple[str, ...]) -> None:
        self.compiled = statement.compile(dialect=dialect, column_keys=list(keys))
        columns = list(getattr(statement, "selected_columns", ()))
        self.results = [
            c.type.dialect_impl(dialect).result_processor(dialect, None) for c in columns
        ]
        self.fields = collections.namedtuple(  # type: ignore[misc]
            "Row", [str(c.key) for c in columns], rename=True
        )
        #: SQL, parameter names and processors, and the statement's own parameter
        #: values, when no parameter is expanded (rendered per execution)
        self.fixed: tuple[str, Sequence[str], dict[str, Any], dict[str, Any]] | None = None
        #: the bind processors of the compiled parameters (those of the expanded ones
        #: come with each expansion), as SQLAlchemy's execution applies them
        self.processors: dict[str, Any] = {}
        for name, bind in self.compiled.binds.items():
            proc = bind.type.dialect_impl(dialect).bind_processor(dialect)
            if proc is not None:
                self.processors[name] = proc
        if not any(b.expanding for b in self.compiled.binds.values()):
            state = self.compiled.construct_expanded_state({k: None for k in keys})
            names = tuple(state.positiontup or ())
            self.fixed = (state.statement, names, self.processors, dict(state.parameters))

    def args(self, row: dict[str, Any]) -> tuple[str, tuple[Any, ...]]:
        """The SQL text and the DBAPI's positional parameters for ``row``."""
        if self.fixed is not None:
            sql, names, processors, own = self.fixed
            values = [row[n] if n in row else own[n] for n in names]
        else:
            state = self.compiled.construct_expanded_state(row)
            sql, names = state.statement, state.positiontup or ()
            processors = {**self.processors, **state.processors}
            values = [state.parameters[n] for n in names]
        return sql, tuple(
            v if (proc := processors.get(n)) is None else proc(v)
            for n, v in zip(names, values, strict=True)
        )

    def row(self, raw: Sequence[Any]) -> Any:
        return self.fields(
            *(v if f is None else f(v) for f, v in zip(self.results, raw, strict=True))
        )


@functools.lru_cache(maxsize=256)
def _compiled(statement: Any, dialect: Any, keys: tuple[str, ...]) -> _Compiled:
    return _Compiled(statement, dialect, keys)
