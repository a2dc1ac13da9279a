"""A terminal in raw (cbreak) mode for the keyboard nodes, restored on exit."""
import select
import sys
import termios
import tty


class RawTerminal:
    def __init__(self, stream=sys.stdin, out=sys.stdout):
        self.stream, self.out = stream, out
        self._saved = None

    def __enter__(self):
        if self.stream.isatty():
            self._saved = termios.tcgetattr(self.stream)
            tty.setcbreak(self.stream.fileno())
            attrs = termios.tcgetattr(self.stream)
            attrs[3] &= ~termios.ISIG  # deliver Ctrl-C as a key so the node can stop the robot first
            termios.tcsetattr(self.stream, termios.TCSADRAIN, attrs)
        return self

    def __exit__(self, *exc):
        if self._saved is not None:
            termios.tcsetattr(self.stream, termios.TCSADRAIN, self._saved)
        self.out.write("\n")
        self.out.flush()

    def read_key(self, timeout: float) -> str:
        ready, _, _ = select.select([self.stream], [], [], timeout)
        return self.stream.read(1) if ready else ""

    def write(self, text: str) -> None:
        self.out.write(text.replace("\n", "\r\n") if self._saved else text)
        self.out.flush()

    def status(self, line: str) -> None:
        self.out.write("\r\x1b[K" + line)
        self.out.flush()
