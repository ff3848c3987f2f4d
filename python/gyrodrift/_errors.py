"""The exceptions of gyrodrift: one class per libgyro error code (gyro::Errc).

Every failure of a gyrodrift function raises a subclass of Error carrying
the code (``e.code``, the stable name such as ``"parse_error"``; ``e.errc``,
its number in gyro/result.h) and the message (``e.message``, naming
file:line for a bad log). Catch Error for all of them, or one subclass.
"""


class Error(Exception):
    """A libgyro failure: ``code`` (str), ``errc`` (int) and ``message``."""

    code = "error"

    def __init__(self, errc, message):
        super().__init__(errc, message)
        self.errc = int(errc)
        self.message = str(message)

    def __str__(self):
        return self.message

    def __repr__(self):
        return f"{type(self).__name__}({self.message!r})"


class InvalidArgument(Error, ValueError):
    """A parameter outside its domain: NaN in data, a 2-D array, bad options."""
    code = "invalid_argument"


class TooFewPoints(Error, ValueError):
    """A fit or statistic needs more data than given."""
    code = "too_few_points"


class RankDeficient(Error, ValueError):
    """A fit whose design matrix is singular (e.g. every t equal)."""
    code = "rank_deficient"


class ParseError(Error, ValueError):
    """Malformed input text; the message names file:line."""
    code = "parse_error"


class MissingMetadata(Error, ValueError):
    """A required ``# key: value`` line or column is absent."""
    code = "missing_metadata"


class DuplicateRun(Error, ValueError):
    """Two logs with the same samples and round; the message names both."""
    code = "duplicate_run"


class IoError(Error):
    """A file could not be opened, read or written."""
    code = "io_error"


class ProtocolError(Error, ValueError):
    """Bytes that do not form a valid frame or command."""
    code = "protocol_error"


class NotFound(Error, LookupError):
    """A named thing (file, key, condition) does not exist."""
    code = "not_found"


# gyro::Errc numbers, in gyro/result.h's order (new codes are only appended).
_BY_ERRC = {
    1: InvalidArgument,
    2: TooFewPoints,
    3: RankDeficient,
    4: ParseError,
    5: MissingMetadata,
    6: DuplicateRun,
    7: IoError,
    8: ProtocolError,
    9: NotFound,
}


def error_class(errc):
    """The class for a gyro::Errc number (Error itself for an unknown one)."""
    return _BY_ERRC.get(int(errc), Error)
