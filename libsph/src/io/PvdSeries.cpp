// ParaView .pvd collections: written as plain text (it is a short file), parsed with VTK's own
// XML parser so that whatever ParaView accepts, a restart accepts too.
#include "sph/io/PvdSeries.hpp"

#include "sph/core/Error.hpp"
#include "VtkMessages.hpp"

#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <locale>
#include <sstream>
#include <system_error>

namespace sph {

namespace {

namespace fs = std::filesystem;

using io::MessageCollector;

std::string xmlEscape(const std::string& s)
{
    std::string out;
    for (const char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&apos;"; break;
        default: out += c;
        }
    }
    return out;
}

// Locale-independent, whole-string number parsing ("0.1" but not "0.1x" or "").
bool parseReal(const char* text, Real& value)
{
    if (!text) return false;
    std::string s = text;
    const auto first = s.find_first_not_of(" \t\r\n");
    const auto last = s.find_last_not_of(" \t\r\n");
    if (first == std::string::npos) return false;
    s = s.substr(first, last - first + 1);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return ec == std::errc() && end == s.data() + s.size() && std::isfinite(value);
}

} // namespace

PvdSeries::PvdSeries(fs::path casePath, std::string setName)
    : casePath_(std::move(casePath)), path_(casePath_ / (setName + ".pvd"))
{
}

bool PvdSeries::sameTime(Real a, Real b)
{
    return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

bool PvdSeries::load()
{
    entries_.clear();
    std::error_code ec;
    if (!fs::exists(path_, ec)) return false;
    auto fail = [&](const std::string& what) {
        throw Error("Cannot read ParaView series '" + path_.string() + "': " + what);
    };
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("cannot open the file");

    vtkNew<vtkXMLDataParser> parser;
    vtkNew<MessageCollector> messages;
    parser->AddObserver(vtkCommand::ErrorEvent, messages);
    parser->AddObserver(vtkCommand::WarningEvent, messages);
    parser->SetStream(&in);
    const int ok = parser->Parse();
    parser->SetStream(nullptr);
    if (!ok || !messages->messages.empty()) {
        fail(messages->messages.empty() ? "not valid XML" : messages->joined());
    }
    vtkXMLDataElement* root = parser->GetRootElement();
    if (!root || std::string(root->GetName()) != "VTKFile" || !root->GetAttribute("type")
        || std::string(root->GetAttribute("type")) != "Collection") {
        fail("not a VTKFile of type Collection");
    }
    vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
    if (!collection) fail("no <Collection> element");

    std::vector<Entry> read;
    for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
        vtkXMLDataElement* e = collection->GetNestedElement(k);
        if (std::string(e->GetName()) != "DataSet") continue;
        const std::string where = "<DataSet> " + std::to_string(read.size() + 1);
        Entry entry{0.0, ""};
        if (!parseReal(e->GetAttribute("timestep"), entry.time)) {
            fail(where + " has no valid timestep");
        }
        const char* file = e->GetAttribute("file");
        if (!file || !*file) fail(where + " has no file");
        entry.file = file;
        read.push_back(entry);
    }
    // One by one, so a hand-edited file with repeated or unsorted times is tidied up.
    for (const auto& e : read) insert(e);
    return true;
}

void PvdSeries::add(Real time, const std::string& relativeVtpPath)
{
    if (!std::isfinite(time)) {
        throw Error("ParaView series '" + path_.string() + "': time is not finite");
    }
    insert(Entry{time, relativeVtpPath});
    write();
}

void PvdSeries::insert(const Entry& e)
{
    auto same = std::find_if(entries_.begin(), entries_.end(),
                             [&](const Entry& x) { return sameTime(x.time, e.time); });
    if (same != entries_.end()) {
        *same = e;
        return;
    }
    auto after = std::upper_bound(entries_.begin(), entries_.end(), e.time,
                                  [](Real t, const Entry& x) { return t < x.time; });
    entries_.insert(after, e);
}

void PvdSeries::truncateAfter(Real time)
{
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& x) {
                                      return x.time > time && !sameTime(x.time, time);
                                  }),
                   entries_.end());
    write();
}

void PvdSeries::write() const
{
    auto fail = [&](const std::string& what) {
        throw Error("Cannot write ParaView series '" + path_.string() + "': " + what);
    };
    std::ostringstream xml;
    xml.imbue(std::locale::classic()); // '.' as decimal point whatever LC_NUMERIC says
    xml.precision(17);                 // %.17g: the time round-trips exactly
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n";
    for (const auto& e : entries_) {
        xml << "    <DataSet timestep=\"" << e.time << "\" part=\"0\" file=\""
            << xmlEscape(e.file) << "\"/>\n";
    }
    xml << "  </Collection>\n"
        << "</VTKFile>\n";

    std::error_code ec;
    if (!casePath_.empty()) {
        fs::create_directories(casePath_, ec);
        if (ec) fail("cannot create folder '" + casePath_.string() + "': " + ec.message());
    }
    const fs::path tmp = path_.parent_path() / ("." + path_.filename().string() + ".tmp");
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) fail("cannot open '" + tmp.string() + "'");
        const std::string text = xml.str();
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.close();
        if (!out) {
            fs::remove(tmp, ec);
            fail("cannot write '" + tmp.string() + "'");
        }
    }
    fs::rename(tmp, path_, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        fail("cannot rename '" + tmp.string() + "': " + ec.message());
    }
}

} // namespace sph
