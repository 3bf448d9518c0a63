# IDL contracts, compiled by fastddsgen into the build tree.
