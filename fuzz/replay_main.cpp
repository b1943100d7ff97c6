// Without libFuzzer: runs a fuzz target on the files (or every file of the folders) named on
// the command line, as libFuzzer runs it on one input, so that ctest can replay the seed
// corpus and every input that once broke a reader.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size);

int
main (int argc, char** argv)
{
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    std::error_code code;
    if (std::filesystem::is_directory (argv[i], code)) {
      for (const auto& entry : std::filesystem::directory_iterator (argv[i]))
        if (entry.is_regular_file ())
          inputs.push_back (entry.path ());
    }
    else if (std::filesystem::is_regular_file (argv[i], code))
      inputs.push_back (argv[i]);
    else {
      std::fprintf (stderr, "%s: no such file or folder\n", argv[i]);
      return 1;
    }
  }
  if (inputs.empty ()) {
    std::fprintf (stderr, "usage: %s FILE_OR_FOLDER... (no inputs given or found)\n", argv[0]);
    return 1;
  }
  for (const std::filesystem::path& input : inputs) {
    std::ifstream in (input, std::ios::binary);
    const std::string bytes ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char> ());
    LLVMFuzzerTestOneInput (reinterpret_cast<const std::uint8_t*> (bytes.data ()), bytes.size ());
  }
  std::printf ("%zu inputs ran\n", inputs.size ());
  return 0;
}
