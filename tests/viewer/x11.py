#!/usr/bin/env python3
"""What a person does to a window, on an X display, for the viewer's test:

    x11.py DISPLAY close TITLE     asks the window whose title starts with TITLE to close,
                                   as a window manager does for its close button (a
                                   WM_DELETE_WINDOW client message)
    x11.py DISPLAY scroll N X Y    turns the mouse wheel N clicks forward (N < 0: back)
                                   with the pointer at X, Y (XTest)

Exits 1 when there is no such window.
"""
import sys
import time

from Xlib import X, display, protocol
from Xlib.ext import xtest


def windows(window):
    yield window
    for child in window.query_tree().children:
        yield from windows(child)


def close(screen, title):
    delete = screen.intern_atom("WM_DELETE_WINDOW")
    protocols = screen.intern_atom("WM_PROTOCOLS")
    for window in windows(screen.screen().root):
        name = window.get_wm_name()
        if isinstance(name, bytes):
            name = name.decode(errors="replace")
        if name and name.startswith(title):
            event = protocol.event.ClientMessage(window=window, client_type=protocols,
                                                 data=(32, [delete, X.CurrentTime, 0, 0, 0]))
            window.send_event(event, event_mask=X.NoEventMask)
            screen.flush()
            print(f"asked '{name}' to close")
            return 0
    print(f"no window titled '{title}...'")
    return 1


def scroll(screen, clicks, x, y):
    xtest.fake_input(screen, X.MotionNotify, x=x, y=y)
    button = 4 if clicks > 0 else 5  # X's wheel: 4 forward, 5 back
    for _ in range(abs(clicks)):
        xtest.fake_input(screen, X.ButtonPress, button)
        xtest.fake_input(screen, X.ButtonRelease, button)
        screen.sync()
        time.sleep(0.05)
    print(f"scrolled {clicks} clicks at {x}, {y}")
    return 0


def main():
    screen = display.Display(sys.argv[1])
    if sys.argv[2] == "close":
        return close(screen, sys.argv[3])
    if sys.argv[2] == "scroll":
        return scroll(screen, int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]))
    print(f"unknown action '{sys.argv[2]}'")
    return 2


if __name__ == "__main__":
    sys.exit(main())
