"""Device models attached to the chips' pins (the cassette decks, the teletype, ...)."""
