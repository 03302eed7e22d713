#!/usr/bin/env python3
"""Asks the window whose title starts with TITLE on DISPLAY to close, as a window manager
does when its close button is pressed: a WM_DELETE_WINDOW client message.

    close_window.py DISPLAY TITLE      (exit 1 if no such window)
"""
import sys

from Xlib import X, display, protocol


def windows(window):
    yield window
    for child in window.query_tree().children:
        yield from windows(child)


def main():
    screen = display.Display(sys.argv[1])
    title = sys.argv[2]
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


if __name__ == "__main__":
    sys.exit(main())
