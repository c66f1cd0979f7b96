//! Synthetic files of every processor format and plate type.
