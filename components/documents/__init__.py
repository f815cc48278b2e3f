"""Reading documents with their lines kept, and errors that name the file, line and key."""
