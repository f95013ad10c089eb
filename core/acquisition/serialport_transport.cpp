// The libserialport side of transport.h: listing, opening and line settings of real serial
// ports. Reads and writes go through poll(2) on the port's descriptor (posix_transport.cpp),
// because libserialport 0.1.1 reports a hang-up as an ordinary timeout (DESIGN.md section 4).
#include <cstdio>
#include <filesystem>
#include <string_view>

#include <libserialport.h>
#include <sys/stat.h>

#include "acquisition/posix_transport.h"
#include "base/error.h"

namespace lithoscan::acq {
namespace detail {
namespace {

std::string spError(const char* what) {
    char* msg = sp_last_error_message();
    std::string s = std::string(what) + ": " + (msg ? msg : "unknown error");
    if (msg) sp_free_error_message(msg);
    return s;
}

class SerialportTransport final : public Transport {
public:
    SerialportTransport(sp_port* port, std::string path) : port_(port), path_(std::move(path)) {
        sp_get_port_handle(port_, &fd_);
    }
    ~SerialportTransport() override { close(); }

    IoResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
        if (!port_) return {IoStatus::Disconnected, 0, path_ + ": not open"};
        return pollRead(fd_, buffer, timeout);
    }
    IoResult write(std::span<const std::uint8_t> data, std::chrono::milliseconds timeout) override {
        if (!port_) return {IoStatus::Disconnected, 0, path_ + ": not open"};
        return pollWrite(fd_, data, timeout);
    }
    void close() override {
        if (port_) {
            sp_close(port_);
            sp_free_port(port_);
        }
        port_ = nullptr;
        fd_ = -1;
    }
    bool isOpen() const override { return port_ != nullptr; }
    std::string description() const override { return path_ + " (libserialport)"; }
    void discardInput() override {
        if (port_) sp_flush(port_, SP_BUF_INPUT);
    }

private:
    sp_port* port_;
    int fd_ = -1;
    std::string path_;
};

}  // namespace

OpenResult openSerialport(const std::string& path, const SerialSettings& s) {
    sp_port* port = nullptr;
    if (sp_get_port_by_name(path.c_str(), &port) != SP_OK) return OpenError{path + ": " + spError("not a serial port")};
    if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
        OpenError e{path + ": " + spError("cannot open")};
        sp_free_port(port);
        return e;
    }
    sp_port_config* cfg = nullptr;
    bool ok = sp_new_config(&cfg) == SP_OK;
    ok = ok && sp_set_config_baudrate(cfg, s.baudRate) == SP_OK;
    ok = ok && sp_set_config_bits(cfg, s.dataBits) == SP_OK;
    ok = ok && sp_set_config_parity(cfg, s.parity == Parity::None ? SP_PARITY_NONE
                                         : s.parity == Parity::Odd ? SP_PARITY_ODD : SP_PARITY_EVEN) == SP_OK;
    ok = ok && sp_set_config_stopbits(cfg, s.stopBits) == SP_OK;
    ok = ok && sp_set_config_flowcontrol(cfg, s.flowControl == FlowControl::None ? SP_FLOWCONTROL_NONE
                                              : s.flowControl == FlowControl::RtsCts ? SP_FLOWCONTROL_RTSCTS
                                                                                     : SP_FLOWCONTROL_XONXOFF) == SP_OK;
    ok = ok && sp_set_config(port, cfg) == SP_OK;
    if (cfg) sp_free_config(cfg);
    if (!ok) {
        OpenError e{path + ": " + spError("cannot apply the line settings")};
        sp_close(port);
        sp_free_port(port);
        return e;
    }
    sp_flush(port, SP_BUF_BOTH);
    return std::unique_ptr<Transport>(new SerialportTransport(port, path));
}

}  // namespace detail

std::vector<PortInfo> listSerialPorts() {
    sp_port** ports = nullptr;
    if (sp_list_ports(&ports) != SP_OK) throw Error(detail::spError("cannot list serial ports"));
    std::vector<PortInfo> out;
    for (sp_port** p = ports; p && *p; ++p) {
        PortInfo info;
        info.path = sp_get_port_name(*p);
        const char* desc = sp_get_port_description(*p);
        info.description = desc ? desc : "";
        switch (sp_get_port_transport(*p)) {
            case SP_TRANSPORT_USB: {
                info.transport = "usb";
                int vid = 0, pid = 0;
                if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
                    char buf[32];
                    std::snprintf(buf, sizeof buf, " (USB %04x:%04x", vid, pid);
                    info.description += buf;
                    if (const char* serial = sp_get_port_usb_serial(*p)) info.description += std::string(", serial ") + serial;
                    info.description += ")";
                }
                break;
            }
            case SP_TRANSPORT_BLUETOOTH: info.transport = "bluetooth"; break;
            default: info.transport = "native"; break;
        }
        out.push_back(std::move(info));
    }
    sp_free_port_list(ports);
    return out;
}

OpenResult openTransport(const std::string& path, const SerialSettings& settings, TransportKind kind) {
    if (kind == TransportKind::Posix) return detail::openPosix(path, settings);
    if (kind == TransportKind::Serialport) return detail::openSerialport(path, settings);
    // Auto: ptys, FIFOs and files go to POSIX; libserialport 0.1.1 cannot open a pty.
    std::error_code ec;
    const auto real = std::filesystem::canonical(path, ec);
    if (ec) return OpenError{path + ": " + ec.message()};
    const std::string r = real.string();
    struct stat st {};
    if (::stat(r.c_str(), &st) != 0 || !S_ISCHR(st.st_mode) || r.starts_with("/dev/pts/") || r == "/dev/ptmx")
        return detail::openPosix(path, settings);
    auto viaSp = detail::openSerialport(r, settings);
    if (std::holds_alternative<std::unique_ptr<Transport>>(viaSp)) return viaSp;
    auto viaPosix = detail::openPosix(path, settings);
    if (std::holds_alternative<std::unique_ptr<Transport>>(viaPosix)) return viaPosix;
    return viaSp;  // libserialport's reason is the more telling one for a real port
}

}  // namespace lithoscan::acq
