#pragma once
// Collects VTK's error and warning messages so they become one sph::Error instead of text on the
// terminal (an object with an observer does not print to vtkOutputWindow). Private to src/io.
#include <vtkCommand.h>
#include <vtkObject.h>

#include <string>
#include <vector>

namespace sph::io {

class MessageCollector : public vtkCommand {
public:
    static MessageCollector* New() { return new MessageCollector; }
    void Execute(vtkObject*, unsigned long, void* callData) override
    {
        std::string text = callData ? static_cast<const char*>(callData) : "unknown VTK error";
        while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
        messages.push_back(text);
    }
    std::string joined() const
    {
        std::string out;
        for (const auto& m : messages) out += (out.empty() ? "" : "; ") + m;
        return out;
    }
    std::vector<std::string> messages;
};

} // namespace sph::io
