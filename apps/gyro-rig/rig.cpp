// rig.cpp: see rig.h.
#include "rig.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "gyro/text_escape.h"

namespace gyro::rig {

namespace {

constexpr std::uint32_t kCpuHz = 16'000'000;
constexpr avr_cycle_count_t kSliceCycles = 1600;  // 100 us
constexpr int kSlicesPerService = 10;             // 1 ms
constexpr unsigned kMaxInFlight = 16;             // bytes in simavr's 64-byte RX FIFO
// How far apart the two ends' bauds may be and still understand each
// other: an 8N1 receiver resynchronises on every start bit and samples
// mid-bit, so the 10th bit drifts by 10 x the error; about 3 % is the usual
// limit of both ends together (115200 on the AVR is 2.1 % fast: 117647).
constexpr double kBaudTolerance = 0.03;

// The termios speed constant's rate (0: not one of these, e.g. BOTHER).
std::uint32_t baud_of(speed_t s) {
  switch (s) {
    case B9600:
      return 9600;
    case B19200:
      return 19200;
    case B38400:
      return 38400;
    case B57600:
      return 57600;
    case B115200:
      return 115200;
    case B230400:
      return 230400;
    case B460800:
      return 460800;
    case B500000:
      return 500000;
    case B576000:
      return 576000;
    case B921600:
      return 921600;
    case B1000000:
      return 1000000;
    case B1152000:
      return 1152000;
    case B1500000:
      return 1500000;
    case B2000000:
      return 2000000;
    default:
      return 0;
  }
}

// The rig does its own pacing; simavr's default would usleep() in SLEEP.
void no_sleep(avr_t*, avr_cycle_count_t) {}

const char* kTwiIrqNames[2] = {"8<mpu6050.in", "32>mpu6050.out"};

avr_uart_t* find_uart(avr_t* avr, char name) {
  for (avr_io_t* io = avr->io_port; io != nullptr; io = io->next) {
    if (io->kind != nullptr && std::strcmp(io->kind, "uart") == 0 &&
        io->irq_ioctl_get == static_cast<std::uint32_t>(AVR_IOCTL_UART_GETIRQ(name))) {
      return reinterpret_cast<avr_uart_t*>(io);  // avr_uart_t starts with its avr_io_t
    }
  }
  return nullptr;
}

// The last terminated AVR (see ~Rig).
avr_t* volatile g_terminated_avr = nullptr;  // volatile: the store must happen

// Bytes waiting in simavr's UART input FIFO (its ring: read/write cursors).
unsigned fifo_used(const uart_fifo_t& f) {
  const unsigned size = uart_fifo_fifo_size;
  return (static_cast<unsigned>(f.write) + size - static_cast<unsigned>(f.read)) & (size - 1u);
}

// elf_read_firmware() mallocs the sections and symbols; avr_load_firmware()
// copies what it keeps (this simavr is built without CONFIG_SIMAVR_TRACE,
// the only user of the symbols), so they are freed after the load.
void free_firmware(elf_firmware_t& fw) {
  std::free(fw.flash);
  std::free(fw.eeprom);
  std::free(fw.fuse);
  std::free(fw.lockbits);
#if ELF_SYMBOLS
  for (std::uint32_t i = 0; i < fw.symbolcount; ++i) std::free(fw.symbol[i]);
  std::free(fw.symbol);
#endif
  fw.flash = fw.eeprom = fw.fuse = fw.lockbits = nullptr;
}

}  // namespace

Rig::Rig(RigOptions options)
    : opt_(std::move(options)),
      mpu_(opt_.sensor, opt_.seed),
      adapter_(opt_.adapter),
      garbage_rng_(opt_.seed ^ 0x6A09E667F3BCC908ull),
      garble_rng_(opt_.seed ^ 0xBB67AE8584CAA73Bull) {}

Result<std::unique_ptr<Rig>> Rig::create(RigOptions options) {
  if (!(options.speed >= 0.0) || !std::isfinite(options.speed)) {
    return make_error(Errc::invalid_argument, "--speed must be a finite number >= 0");
  }
  if (!(options.duration_s >= 0.0)) return make_error(Errc::invalid_argument, "--duration must be >= 0");
  struct stat fst {};
  if (::stat(options.firmware.c_str(), &fst) != 0 || !S_ISREG(fst.st_mode)) {
    return make_error(Errc::not_found, fmt::format("firmware '{}': no such file", options.firmware));
  }
  std::unique_ptr<Rig> r(new Rig(std::move(options)));

  // --- the AVR ------------------------------------------------------------------
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(r->opt_.firmware.c_str(), &fw) != 0) {
    free_firmware(fw);
    return make_error(Errc::io_error, fmt::format("firmware '{}': not a readable AVR ELF", r->opt_.firmware));
  }
  std::snprintf(fw.mmcu, sizeof fw.mmcu, "%s", "atmega328p");
  fw.frequency = kCpuHz;
  r->avr_ = avr_make_mcu_by_name("atmega328p");
  if (r->avr_ == nullptr) return make_error(Errc::io_error, "simavr has no atmega328p core");
  avr_init(r->avr_);
  r->avr_->frequency = kCpuHz;
  avr_load_firmware(r->avr_, &fw);
  free_firmware(fw);
  r->avr_->frequency = kCpuHz;
  // The hang fault's target: avr-libc's `_exit: cli; __stop_program: rjmp .`
  // (f8 94 ff cf), entered at the rjmp so that interrupts stay on.
  for (std::uint32_t a = 0; a + 4 <= r->avr_->flashend + 1u; a += 2) {
    const std::uint8_t* f = r->avr_->flash + a;
    if (f[0] == 0xF8 && f[1] == 0x94 && f[2] == 0xFF && f[3] == 0xCF) {
      r->stop_pc_ = a + 2;
      break;
    }
  }
  r->avr_->sleep = no_sleep;

  // --- TWI: the MPU6050 ---------------------------------------------------------
  r->twi_irq_ = avr_alloc_irq(&r->avr_->irq_pool, 0, 2, kTwiIrqNames);
  avr_irq_register_notify(r->twi_irq_ + TWI_IRQ_OUTPUT, &Rig::on_twi, r.get());
  avr_connect_irq(r->twi_irq_ + TWI_IRQ_INPUT,
                  avr_io_getirq(r->avr_, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT));
  avr_connect_irq(avr_io_getirq(r->avr_, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT),
                  r->twi_irq_ + TWI_IRQ_OUTPUT);
  // The bus lines themselves, for the sda-low fault: DDRC writes (SCL
  // clocks by hand) and SDA's input value.
  avr_irq_register_notify(avr_io_getirq(r->avr_, AVR_IOCTL_IOPORT_GETIRQ('C'), IOPORT_IRQ_DIRECTION_ALL),
                          &Rig::on_portc_ddr, r.get());

  // --- UART0 ----------------------------------------------------------------------
  r->uart_ = find_uart(r->avr_, '0');
  if (r->uart_ == nullptr) return make_error(Errc::io_error, "simavr: no UART0 on this core");
  std::uint32_t flags = 0;
  avr_ioctl(r->avr_, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
  flags &= ~static_cast<std::uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POOL_SLEEP);
  avr_ioctl(r->avr_, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
  avr_irq_register_notify(avr_io_getirq(r->avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                          &Rig::on_uart_out, r.get());
  avr_irq_register_notify(avr_io_getirq(r->avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XON),
                          &Rig::on_uart_xon, r.get());
  avr_irq_register_notify(avr_io_getirq(r->avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUT_XOFF),
                          &Rig::on_uart_xoff, r.get());
  r->uart_in_ = avr_io_getirq(r->avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);

  // --- the PC side ------------------------------------------------------------------
  auto pty = Pty::open(r->opt_.link);
  if (!pty) return std::move(pty).error();
  r->pty_ = std::move(*pty);

  if (!r->opt_.truth_path.empty()) {
    r->truth_ = std::fopen(r->opt_.truth_path.c_str(), "w");
    if (r->truth_ == nullptr) {
      return make_error(Errc::io_error,
                        fmt::format("--truth {}: {}", r->opt_.truth_path, std::strerror(errno)));
    }
    fmt::print(r->truth_, "# gyro-rig truth v1\n# seed: {}\n# firmware: {}\n", r->opt_.seed,
               r->opt_.firmware);
    fmt::print(r->truth_, "t_s,index,gyro_z_raw,gyro_z_dps,true_rate_z_dps,bias_z_dps,lsb_per_dps\n");
  }

  if (!r->opt_.control_path.empty()) {
    const char* cp = r->opt_.control_path.c_str();
    struct stat cst {};
    if (::lstat(cp, &cst) == 0) {
      if (!S_ISFIFO(cst.st_mode)) {
        return make_error(Errc::io_error, fmt::format("--control {}: exists and is not a FIFO", cp));
      }
    } else {
      if (::mkfifo(cp, 0600) != 0)
        return make_error(Errc::io_error, fmt::format("mkfifo {}: {}", cp, std::strerror(errno)));
      r->control_created_ = true;
    }
    r->control_fd_ = ::open(cp, O_RDONLY | O_NONBLOCK);
    // Our own writer keeps the FIFO from reporting end-of-file between clients.
    r->control_keepalive_fd_ = ::open(cp, O_WRONLY | O_NONBLOCK);
    if (r->control_fd_ < 0 || r->control_keepalive_fd_ < 0) {
      return make_error(Errc::io_error, fmt::format("open {}: {}", cp, std::strerror(errno)));
    }
  }
  return r;
}

Rig::~Rig() {
  if (truth_ != nullptr) std::fclose(truth_);
  if (control_fd_ >= 0) ::close(control_fd_);
  if (control_keepalive_fd_ >= 0) ::close(control_keepalive_fd_);
  if (control_created_) ::unlink(opt_.control_path.c_str());
  pty_.close();
  if (avr_ != nullptr) {
    // simavr 1.6 cannot free all it allocated (IRQ names, notify hooks hang
    // off the avr_t): terminate it and keep it reachable until exit rather
    // than leave its pieces dangling.
    avr_terminate(avr_);
    g_terminated_avr = avr_;
  }
}

std::uint64_t Rig::sim_ns() const noexcept { return avr_->cycle * 125u / 2u; }  // 62.5 ns a cycle

double Rig::wall_s() const noexcept {
  return std::chrono::duration<double>(Clock::now() - wall_start_).count();
}

std::int64_t Rig::wall_ns() const noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - wall_start_).count();
}

// --- simavr callbacks ----------------------------------------------------------------

// The model hangs on simavr's TWI IRQs the way simavr's i2c_eeprom part
// does. Each bus message first advances it to the AVR's simulated time
// (cycle / 16 MHz), so the sensor's sample clock and noise follow simulated
// time exactly.
void Rig::on_twi(avr_irq_t*, std::uint32_t value, void* param) {
  Rig& r = *static_cast<Rig*>(param);
  avr_twi_msg_irq_t v;
  v.u.v = value;
  const std::uint8_t msg = static_cast<std::uint8_t>(v.u.twi.msg);
  const std::uint8_t addr = static_cast<std::uint8_t>(v.u.twi.addr);
  r.mpu_.advance_to_ns(r.sim_ns());
  if ((msg & TWI_COND_STOP) != 0) {
    r.mpu_.stop();
    r.twi_selected_ = false;
  }
  if ((msg & TWI_COND_START) != 0) {
    if (r.sda_hold_clocks_ > 0) {  // SDA held low: no START reaches anyone
      r.twi_selected_ = false;
      ++r.st_.i2c_sda_held;
      return;
    }
    const bool read = (addr & 1u) != 0;
    r.twi_selected_ = r.mpu_.start(static_cast<std::uint8_t>(addr >> 1), read);
    if (r.twi_selected_) {
      avr_raise_irq(r.twi_irq_ + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, addr, 1));
      if (read) r.write_truth();
    }
    return;
  }
  if (!r.twi_selected_) return;
  if ((msg & TWI_COND_WRITE) != 0) {
    if (r.mpu_.write_byte(static_cast<std::uint8_t>(v.u.twi.data))) {
      avr_raise_irq(r.twi_irq_ + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_ACK, addr, 1));
    }
  }
  if ((msg & TWI_COND_READ) != 0) {
    const std::uint8_t data = r.mpu_.read_byte((msg & TWI_COND_ACK) != 0);
    avr_raise_irq(r.twi_irq_ + TWI_IRQ_INPUT, avr_twi_irq_msg(TWI_COND_READ, addr, data));
  }
}

namespace {
constexpr std::uint8_t kSdaBit = 1u << 4;  // PC4 = A4
constexpr std::uint8_t kSclBit = 1u << 5;  // PC5 = A5
}  // namespace

// The firmware's bus recovery drives the pins as open-drain lines, so SCL
// (PC5) released -- DDRC bit 5 going from 1 to 0 -- is a rising clock edge.
// After the sda-low fault's count of them the sensor lets go of SDA.
void Rig::on_portc_ddr(avr_irq_t*, std::uint32_t value, void* param) {
  Rig& r = *static_cast<Rig*>(param);
  const auto ddr = static_cast<std::uint8_t>(value & 0xFFu);
  const bool scl_released = (r.portc_ddr_ & kSclBit) != 0 && (ddr & kSclBit) == 0;
  r.portc_ddr_ = ddr;
  if (!scl_released) return;
  ++r.st_.scl_clocks;
  if (r.sda_hold_clocks_ == 0) return;
  ++r.sda_clocks_seen_;
  if (--r.sda_hold_clocks_ == 0) {
    r.set_sda_external(true);
    fmt::print("gyro-rig: SDA released after {} SCL clocks at sim {:.3f} s\n", r.sda_clocks_seen_,
               static_cast<double>(r.sim_ns()) / 1e9);
  }
}

// What SDA reads while the AVR does not drive it (simavr's "external" pin
// value of PC4): low while the sensor holds it, else the pull-up.
void Rig::set_sda_external(bool high) {
  avr_ioport_external_t ext{};
  ext.name = 'C';
  ext.mask = kSdaBit;
  ext.value = high ? kSdaBit : 0;
  avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL('C'), &ext);
  if ((portc_ddr_ & kSdaBit) == 0) {
    avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('C'), 4), high ? 1u : 0u);
  }
}

// Every byte the firmware writes to UDR0 (UART_IRQ_OUTPUT) is queued for the
// pty; a full pty keeps it queued, nothing is dropped. At a wrong speed the
// PC gets a pseudo-random byte (from the seed) instead, as on a real line.
void Rig::on_uart_out(avr_irq_t*, std::uint32_t value, void* param) {
  Rig& r = *static_cast<Rig*>(param);
  if (!r.pty_.is_open()) {
    ++r.st_.discarded_by_fault;
    return;
  }
  r.update_uart_baud();  // the firmware may have switched since the last slice
  if (!r.bauds_match()) {
    value = static_cast<std::uint32_t>(r.garble_rng_.next_u64() & 0xFFu);
    ++r.st_.baud_garbled;
  }
  if (r.adapter_.spec().kind == AdapterKind::ideal) {
    r.to_pc_.push_back(static_cast<char>(value & 0xFFu));
  } else {
    r.adapter_.from_device(static_cast<std::uint8_t>(value & 0xFFu), r.wall_ns());
  }
  if (r.delay_armed_s_ >= 0.0 && r.hold_until_s_ < 0.0) {  // `delay`: this byte starts the late reply
    r.hold_until_s_ = r.wall_s() + r.delay_armed_s_;
    r.delay_armed_s_ = -1.0;
  }
}

void Rig::on_uart_xon(avr_irq_t*, std::uint32_t, void* param) {
  static_cast<Rig*>(param)->uart_xoff_ = false;
}

void Rig::on_uart_xoff(avr_irq_t*, std::uint32_t value, void* param) {
  static_cast<Rig*>(param)->uart_xoff_ = value != 0;
}

// --- baud ------------------------------------------------------------------------------

// The speed the firmware programmed: F_CPU / (8 or 16) / (UBRR0 + 1).
void Rig::update_uart_baud() {
  if (!avr_regbit_get(avr_, uart_->rxen) && !avr_regbit_get(avr_, uart_->txen)) return;
  // (uint8_t values: each is widened to unsigned before the shift, so -O0's
  // -Wsign-conversion sees no int in between.)
  const unsigned ubrr_low = avr_regbit_get(avr_, uart_->ubrrl);
  const unsigned ubrr_high = avr_regbit_get(avr_, uart_->ubrrh);
  const unsigned ubrr = ubrr_low | (ubrr_high << 8u);
  const unsigned u2x = avr_regbit_get(avr_, uart_->u2x);
  const auto baud = static_cast<std::uint32_t>(kCpuHz / ((ubrr + 1u) * (u2x != 0 ? 8u : 16u)));
  if (baud == uart_baud_) return;
  uart_baud_ = baud;
  fmt::print("gyro-rig: uart {} baud (UBRR0 {}, U2X0 {}) at sim {:.3f} s\n", baud, ubrr, u2x,
             static_cast<double>(sim_ns()) / 1e9);
}

// The PC's speed is the pty's termios speed as the client set it:
// tcgetattr on the master reads the slave's.
void Rig::update_pc_baud() {
  if (!pty_.is_open()) return;
  termios t{};
  if (::tcgetattr(pty_.master_fd(), &t) != 0) return;
  const std::uint32_t baud = baud_of(::cfgetospeed(&t));
  if (baud == pc_baud_) return;
  pc_baud_ = baud;
  fmt::print("gyro-rig: pc {} baud at sim {:.3f} s\n", baud, static_cast<double>(sim_ns()) / 1e9);
}

bool Rig::bauds_match() const noexcept {
  if (uart_baud_ == 0 || pc_baud_ == 0) return uart_baud_ == pc_baud_ || uart_baud_ == 0;
  const double a = static_cast<double>(uart_baud_), b = static_cast<double>(pc_baud_);
  return std::fabs(a - b) <= kBaudTolerance * b;
}

// --- the bridge ------------------------------------------------------------------------

// Moves what the adapter has let through by now into the rig's queues.
void Rig::pull_adapter() {
  if (adapter_.spec().kind == AdapterKind::ideal) return;
  const std::int64_t now = wall_ns();
  if (adapter_.held_for_pc() > 0) to_pc_ += adapter_.take_for_pc(now);
  if (adapter_.held_for_device() > 0) {
    const std::vector<std::uint8_t> b = adapter_.take_for_device(now);
    to_dev_.insert(to_dev_.end(), b.begin(), b.end());
  }
}

bool Rig::adapter_due() const noexcept {
  if (adapter_.spec().kind == AdapterKind::ideal) return false;
  const std::int64_t now = wall_ns();
  const auto pc = adapter_.next_for_pc();
  const auto dev = adapter_.next_for_device();
  return (pc && *pc <= now) || (dev && *dev <= now);
}

// A byte goes to the AVR's receiver only when it can take it: receiver
// enabled (RXEN0; simavr silently drops bytes before Serial.begin), not
// XOFF, and fewer than kMaxInFlight bytes in simavr's 64-byte input FIFO
// (it overwrites when full). Each hand-over is checked: the FIFO must grow
// by one, else the byte counts as dropped.
void Rig::feed_uart() {
  while (to_dev_head_ < to_dev_.size()) {
    if (!avr_regbit_get(avr_, uart_->rxen) || uart_xoff_) return;
    const unsigned before = fifo_used(uart_->input);
    if (before >= kMaxInFlight) return;
    avr_raise_irq(uart_in_, to_dev_[to_dev_head_++]);
    if (fifo_used(uart_->input) == before + 1u) {
      ++st_.pc_to_dev;
    } else {
      ++st_.dropped;  // simavr refused it: should never happen
    }
  }
  to_dev_.clear();
  to_dev_head_ = 0;
}

void Rig::write_truth() {
  const Mpu6050Sample& s = mpu_.snapshot();
  if (truth_ == nullptr || s.index == 0 || s.index == truth_last_index_) return;
  truth_last_index_ = s.index;
  fmt::print(truth_, "{:.9f},{},{},{:.6f},{:.6f},{:.6f},{}\n", static_cast<double>(s.t_ns) / 1e9, s.index,
             s.gyro_raw[2], s.measured_dps[2], s.true_rate_dps[2], s.bias_dps[2], s.lsb_per_dps);
}

void Rig::apply(const FaultCommand& c) {
  const double now = wall_s();
  fmt::print("gyro-rig: fault {} {} at sim {:.3f} s\n", fault_name(c.kind), c.arg,
             static_cast<double>(sim_ns()) / 1e9);
  switch (c.kind) {
    case FaultKind::disconnect:
      if (pty_.is_open()) {
        st_.discarded_by_fault += to_pc_.size() + adapter_.discard();
        to_pc_.clear();
        pty_.close();
      }
      reconnect_at_s_ = now + c.arg;
      break;
    case FaultKind::garbage:
      for (int i = 0; i < static_cast<int>(c.arg); ++i) {
        to_pc_.push_back(static_cast<char>(garbage_rng_.next_u64() & 0xFFu));
        ++st_.garbage;
      }
      break;
    case FaultKind::stall:
      if (stall_until_s_ < 0.0) stall_start_s_ = now;
      stall_until_s_ = std::max(stall_until_s_, now + c.arg);
      break;
    case FaultKind::i2c_off:
      mpu_.set_responding(false);
      i2c_on_at_ns_ = c.arg > 0.0 ? sim_ns() + static_cast<std::uint64_t>(std::llround(c.arg * 1e9)) : 0;
      break;
    case FaultKind::i2c_on:
      mpu_.set_responding(true);
      i2c_on_at_ns_ = 0;
      break;
    case FaultKind::delay:
      delay_armed_s_ = c.arg;
      break;
    case FaultKind::hang:
      if (stop_pc_ == 0) {
        fmt::print(stderr, "gyro-rig: hang: this firmware has no end-of-program loop; ignored\n");
        break;
      }
      avr_->pc = stop_pc_;
      break;
    case FaultKind::sda_low:
      sda_hold_clocks_ = static_cast<unsigned>(c.arg);
      sda_clocks_seen_ = 0;
      set_sda_external(false);
      break;
  }
}

void Rig::read_control() {
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(control_fd_, buf, sizeof buf);
    if (n <= 0) break;
    control_buf_.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t nl;
  while ((nl = control_buf_.find('\n')) != std::string::npos) {
    const std::string line = control_buf_.substr(0, nl);
    control_buf_.erase(0, nl + 1);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto c = parse_fault_command(line);
    if (c) {
      apply(*c);
    } else {
      fmt::print(stderr, "gyro-rig: control: {}\n", escape_control(c.error().message));
    }
  }
}

bool Rig::service_io(double timeout_s) {
  pollfd fds[2];
  nfds_t n = 0;
  int pty_index = -1, control_index = -1;
  const bool holding = hold_until_s_ >= 0.0;  // a `delay` holds the PC-bound bytes back
  pull_adapter();
  update_pc_baud();
  if (pty_.is_open()) {
    pty_index = static_cast<int>(n);
    fds[n++] = {pty_.master_fd(), static_cast<short>(POLLIN | (to_pc_.empty() || holding ? 0 : POLLOUT)), 0};
  }
  if (control_fd_ >= 0) {
    control_index = static_cast<int>(n);
    fds[n++] = {control_fd_, POLLIN, 0};
  }
  timespec ts{};
  if (timeout_s > 0.0) {
    ts.tv_sec = static_cast<time_t>(timeout_s);
    ts.tv_nsec = static_cast<long>((timeout_s - static_cast<double>(ts.tv_sec)) * 1e9);
  }
  const int rc = ::ppoll(fds, n, &ts, nullptr);
  if (rc < 0) return errno == EINTR;
  if (pty_index >= 0) {
    const short re = fds[pty_index].revents;
    if ((re & POLLIN) != 0) {
      std::uint8_t buf[4096];
      for (;;) {
        const ssize_t got = ::read(pty_.master_fd(), buf, sizeof buf);
        if (got <= 0) break;
        update_pc_baud();  // the client may have switched since the last service
        // At a wrong speed the AVR gets 0x00 for each byte (a slow start bit
        // read at a fast rate), as on a real line.
        if (!bauds_match()) {
          std::fill(buf, buf + got, std::uint8_t{0});
          st_.baud_garbled += static_cast<std::uint64_t>(got);
        }
        if (adapter_.spec().kind == AdapterKind::ideal) {
          to_dev_.insert(to_dev_.end(), buf, buf + got);
        } else {
          adapter_.from_pc(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(got)), wall_ns());
        }
      }
    }
    pull_adapter();
    if (!to_pc_.empty() && !holding) {
      const ssize_t w = ::write(pty_.master_fd(), to_pc_.data(), to_pc_.size());
      if (w > 0) {
        st_.dev_to_pc += static_cast<std::uint64_t>(w);
        to_pc_.erase(0, static_cast<std::size_t>(w));
      } else if (w < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
        fmt::print(stderr, "gyro-rig: write to pty: {}\n", std::strerror(errno));
        st_.dropped += to_pc_.size();
        to_pc_.clear();
      }
    }
  }
  if (control_index >= 0 && (fds[control_index].revents & POLLIN) != 0) read_control();
  return true;
}

// --- the main loop -----------------------------------------------------------------------

RigEnd Rig::run(const volatile std::sig_atomic_t& stop) {
  wall_start_ = Clock::now();
  const std::uint64_t duration_ns =
      opt_.duration_s > 0.0 ? static_cast<std::uint64_t>(std::llround(opt_.duration_s * 1e9)) : 0;
  std::uint64_t slices = 0;
  for (;;) {
    if (stop != 0) return RigEnd::signal;
    if (duration_ns != 0 && sim_ns() >= duration_ns) return RigEnd::duration;
    const bool stalled = stall_until_s_ >= 0.0;
    if (!stalled) {
      const avr_cycle_count_t target = avr_->cycle + kSliceCycles;
      while (avr_->cycle < target) {
        const int state = avr_run(avr_);
        if (state == cpu_Done) return RigEnd::firmware_done;
        if (state == cpu_Crashed) return RigEnd::firmware_crashed;
      }
      pull_adapter();
      feed_uart();
    }
    // Service every 1 ms of simulated time, and at once when the firmware
    // has sent something (so a reply leaves within one slice).
    if (!stalled && ++slices % kSlicesPerService != 0 && to_pc_.empty() && !adapter_due()) continue;

    update_uart_baud();  // printed within 1 ms of a switch; on_uart_out checks it for every byte
    // Timed faults.
    const std::uint64_t now_ns = sim_ns();
    while (next_fault_ < opt_.faults.size() &&
           opt_.faults[next_fault_].at_s * 1e9 <= static_cast<double>(now_ns)) {
      apply(opt_.faults[next_fault_++].command);
    }
    if (i2c_on_at_ns_ != 0 && now_ns >= i2c_on_at_ns_) {
      mpu_.set_responding(true);
      i2c_on_at_ns_ = 0;
      fmt::print("gyro-rig: sensor answers again at sim {:.3f} s\n", static_cast<double>(now_ns) / 1e9);
    }
    double now = wall_s();
    if (stall_until_s_ >= 0.0 && now >= stall_until_s_) {
      paused_s_ += now - stall_start_s_;
      stall_until_s_ = -1.0;
      fmt::print("gyro-rig: stall over\n");
    }
    if (hold_until_s_ >= 0.0 && now >= hold_until_s_) {
      hold_until_s_ = -1.0;
      fmt::print("gyro-rig: delay over\n");
    }
    if (reconnect_at_s_ >= 0.0 && now >= reconnect_at_s_) {
      auto p = Pty::open(opt_.link);
      if (!p) {
        fmt::print(stderr, "gyro-rig: reconnect: {}\n", escape_control(p.error().message));
        return RigEnd::io_error;
      }
      pty_ = std::move(*p);
      reconnect_at_s_ = -1.0;
      fmt::print("gyro-rig: pty {}\n", pty_.slave_path());
    }

    // How long to wait: until the wall clock catches up with simulated time
    // (paced: simulated time / speed), until a stall or disconnect ends, or
    // not at all (speed 0 never sleeps). The wait is a ppoll, so a byte from
    // the PC wakes it.
    double timeout = 0.0;
    if (stall_until_s_ >= 0.0) {
      timeout = std::min(stall_until_s_ - now, 0.01);
    } else if (opt_.speed > 0.0) {
      const double target_wall = static_cast<double>(sim_ns()) / 1e9 / opt_.speed + paused_s_;
      lag_.add(now, now - target_wall);
      timeout = std::min(target_wall - now, 0.05);
    }
    if (reconnect_at_s_ >= 0.0) timeout = std::min(timeout, std::max(0.0, reconnect_at_s_ - now));
    if (hold_until_s_ >= 0.0) timeout = std::min(timeout, std::max(0.0, hold_until_s_ - now));
    // Wake for the adapter's next packet either way.
    for (const auto next : {adapter_.next_for_pc(), adapter_.next_for_device()}) {
      if (next && adapter_.spec().kind != AdapterKind::ideal) {
        timeout = std::min(timeout, std::max(0.0, static_cast<double>(*next) / 1e9 - now));
      }
    }
    if (!service_io(std::max(0.0, timeout))) {
      fmt::print(stderr, "gyro-rig: poll: {}\n", std::strerror(errno));
      return RigEnd::io_error;
    }
  }
}

RigStats Rig::stats() const {
  RigStats s = st_;
  s.sim_s = static_cast<double>(sim_ns()) / 1e9;
  s.wall_s = wall_s();
  s.pending_to_dev = to_dev_.size() - to_dev_head_ + adapter_.held_for_device();
  s.pending_to_pc = to_pc_.size() + adapter_.held_for_pc();
  s.i2c_transactions = mpu_.counters().transactions_acked;
  s.i2c_nacked = mpu_.counters().transactions_nacked;
  s.max_lag_s = lag_.max_lag_s();
  s.max_lag_rise_s = lag_.max_rise_s();
  return s;
}

std::string Rig::stats_line() const {
  const RigStats s = stats();
  return fmt::format(
      "gyro-rig: stats sim_s={:.3f} wall_s={:.3f} speed={:.2f} pc_to_dev={} dev_to_pc={} dropped={} "
      "discarded_by_fault={} garbage={} pending_to_dev={} pending_to_pc={} i2c_transactions={} i2c_nacked={} "
      "i2c_sda_held={} scl_clocks={} baud_garbled={} max_lag_ms={:.1f} max_lag_rise_ms={:.1f}",
      s.sim_s, s.wall_s, s.wall_s > 0.0 ? s.sim_s / s.wall_s : 0.0, s.pc_to_dev, s.dev_to_pc, s.dropped,
      s.discarded_by_fault, s.garbage, s.pending_to_dev, s.pending_to_pc, s.i2c_transactions, s.i2c_nacked,
      s.i2c_sda_held, s.scl_clocks, s.baud_garbled, s.max_lag_s * 1e3, s.max_lag_rise_s * 1e3);
}

}  // namespace gyro::rig
