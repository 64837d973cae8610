"""The `aim65` subcommands: each module offers register(subparsers)."""
