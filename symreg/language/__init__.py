"""The .srg language: its grammar's parser, the statements it builds, the checks, fact values, and
the printer that writes a world back as text."""
