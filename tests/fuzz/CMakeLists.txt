# libFuzzer targets (clang, ASan+UBSan): see format/container.
