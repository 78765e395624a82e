# IDL -> fastddsgen / idlc
