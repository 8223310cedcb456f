// Runs povray in a fresh temporary folder with fixed options and reads its EXR back (pov_runner.h).
#include "refrender/povray/pov_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <system_error>
#include <thread>

#include "core/image/image_io.h"
#include "refrender/povray/temporary_folder.h"

extern char** environ;

namespace mpshade::reference::povray {

namespace fs = std::filesystem;

namespace {

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out.flush()) throw PovRayError("cannot write " + path.string());
}

// POV-Ray's own diagnosis: the lines from the first "Error" (or "error") on, which hold the file, line and
// message of a parse error, or the reason a render stopped. Falls back to the last lines of the log.
std::string povray_error_lines(const std::string& log) {
  size_t at = log.find("Error");
  if (at == std::string::npos) at = log.find("error");
  if (at == std::string::npos) at = log.size() > 800 ? log.size() - 800 : 0;
  size_t line_start = log.rfind('\n', at);
  return log.substr(line_start == std::string::npos ? 0 : line_start + 1);
}

// The environment of the child: ours, with HOME pointing into the temporary folder.
std::vector<std::string> child_environment(const fs::path& home) {
  std::vector<std::string> variables;
  for (char** variable = environ; *variable != nullptr; ++variable)
    if (std::strncmp(*variable, "HOME=", 5) != 0) variables.emplace_back(*variable);
  variables.push_back("HOME=" + home.string());
  return variables;
}

std::vector<char*> as_argv(std::vector<std::string>& strings) {
  std::vector<char*> pointers;
  pointers.reserve(strings.size() + 1);
  for (std::string& s : strings) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  return pointers;
}

struct ExitStatus {
  bool timed_out = false;
  int status = 0;  // waitpid's status
};

// Starts the child with stdout and stderr in files and the folder as working directory, then waits for
// it, killing it when the timeout passes.
ExitStatus run_child(std::vector<std::string> arguments, const fs::path& folder, std::chrono::milliseconds timeout,
                     const fs::path& stdout_path, const fs::path& stderr_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  std::vector<std::string> environment = child_environment(folder);
  std::vector<char*> argv = as_argv(arguments), envp = as_argv(environment);
  pid_t pid = 0;
  int spawn_error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0)
    throw PovRayError("cannot run '" + arguments[0] + "': " + std::strerror(spawn_error) +
                      " (POV-Ray 3.7 is the Debian package povray; ci/setup installs it)");
  auto deadline = std::chrono::steady_clock::now() + timeout;
  ExitStatus result;
  while (true) {
    pid_t waited = waitpid(pid, &result.status, WNOHANG);
    if (waited == pid) return result;
    if (waited < 0 && errno != EINTR)
      throw PovRayError(std::string("waitpid on povray failed: ") + std::strerror(errno));
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &result.status, 0);
      result.timed_out = true;
      return result;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace

std::vector<std::string> povray_arguments(int width, int height) {
  return {"+Iscene.pov",
          "+Oimage.exr",
          "+FE",  // OpenEXR (POV-Ray writes half floats)
          "+UA",  // with alpha: 0 where the primary ray hit nothing, which gives POV-Ray's coverage
          "+W" + std::to_string(width),
          "+H" + std::to_string(height),
          "-A",    // no anti-aliasing: one ray per pixel
          "-D",    // no display window
          "-P",    // no pause at the end
          "+Q9",   // full quality (every finish feature evaluated)
          "+WT1",  // one worker thread: the images are small and the machine is shared
          "-GD",
          "-GS",
          "-GR"};  // quiet debug, statistics and render streams; warnings and errors stay
}

PovRendering render_with_povray(const PovRenderRequest& request) {
  if (request.width <= 0 || request.height <= 0)
    throw PovRayError("POV-Ray render size must be positive, got " + std::to_string(request.width) + " x " +
                      std::to_string(request.height));
  std::optional<TemporaryFolder> folder_holder;
  try {
    folder_holder.emplace("mpshade-povray");
  } catch (const std::runtime_error& error) {
    throw PovRayError(error.what());
  }
  const TemporaryFolder& folder = *folder_holder;
  write_text_file(folder.path() / "scene.pov", request.scene_text);
  for (const fs::path& input : request.input_files) {
    std::error_code error;
    fs::copy_file(input, folder.path() / input.filename(), error);
    if (error)
      throw PovRayError("cannot copy POV-Ray input file " + input.string() + " into " + folder.path().string() + ": " +
                        error.message());
  }
  std::vector<std::string> arguments = povray_arguments(request.width, request.height);
  arguments.insert(arguments.begin(), request.executable);
  fs::path stdout_path = folder.path() / "stdout.txt", stderr_path = folder.path() / "stderr.txt";
  auto start = std::chrono::steady_clock::now();
  ExitStatus exit = run_child(arguments, folder.path(), request.timeout, stdout_path, stderr_path);
  PovRendering result;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.log = read_text_file(stdout_path) + read_text_file(stderr_path);
  if (exit.timed_out)
    throw PovRayError("povray did not finish within " + std::to_string(request.timeout.count()) +
                      " ms and was killed; its last output:\n" + povray_error_lines(result.log));
  if (!WIFEXITED(exit.status) || WEXITSTATUS(exit.status) != 0) {
    std::string how = WIFEXITED(exit.status) ? "exited with status " + std::to_string(WEXITSTATUS(exit.status))
                                             : "was killed by signal " + std::to_string(WTERMSIG(exit.status));
    throw PovRayError("povray " + how + " on the scene; POV-Ray said:\n" + povray_error_lines(result.log));
  }
  try {
    result.image = image::read_image(folder.path() / "image.exr").image;
  } catch (const image::ImageFileError& error) {
    throw PovRayError(std::string("povray reported success but its image is unreadable: ") + error.what() +
                      "\nPOV-Ray said:\n" + povray_error_lines(result.log));
  }
  if (result.image.width() != request.width || result.image.height() != request.height)
    throw PovRayError("povray wrote a " + std::to_string(result.image.width()) + " x " +
                      std::to_string(result.image.height()) + " image, " + std::to_string(request.width) + " x " +
                      std::to_string(request.height) + " was asked for");
  return result;
}

}  // namespace mpshade::reference::povray
