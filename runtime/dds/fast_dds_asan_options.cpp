// AddressSanitizer's options for every executable that links Fast DDS, in the sanitizer build
// only (HELIX_SANITIZE): an interface source of helix::dds, compiled into each such executable
// itself, so no static archive can leave it out.
//
// Debian's Fast DDS 2.9.1 allocates a reader's and a writer's statistics part in
// StatisticsReaderImpl's and StatisticsWriterImpl's constructors (64 and 88 bytes) and frees
// them in ~RTPSReader and ~RTPSWriter as a 56-byte type (sized operator delete). ASan's
// new-delete-type-mismatch check then aborts every process that deletes a DDS reader or writer,
// in the library's own code. ASan's suppression files cannot name that check, so it is off in
// these processes alone: every other ASan and UBSan check stays on in them, and the executables
// without Fast DDS keep this one too. ASAN_OPTIONS still overrides it.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
