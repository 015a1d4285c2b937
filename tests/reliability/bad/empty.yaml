# Only a comment: no keys at all.
