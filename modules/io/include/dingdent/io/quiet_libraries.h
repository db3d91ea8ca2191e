#pragma once
// While an object of this class lives, PCL's console and VTK's warning/error output are
// silenced: their complaints about a bad file are turned into an InputError by the caller
// instead of being printed (io's readers and writers, and modules that call PCL's reader,
// writer or sample consensus themselves, such as synth's real-scan injection). The previous
// settings come back when the last such object (on any thread) is destroyed.
namespace dingdent::io {

class QuietLibraries {
public:
  QuietLibraries();
  ~QuietLibraries();
  QuietLibraries(const QuietLibraries&) = delete;
  QuietLibraries& operator=(const QuietLibraries&) = delete;
};

}  // namespace dingdent::io
