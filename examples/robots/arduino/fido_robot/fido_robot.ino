// fido_robot.ino: an Arduino (Uno-class, AVR) robot that speaks Fido's robot protocol
// (docs/robot-protocol.md) over USB serial at 115200 baud:
//
//     fido serve --robot serial:/dev/ttyACM0
//
// Wiring: an H-bridge (L298N, TB6612, L9110...) driven by one PWM pin and one direction pin per
// motor, and a light sensor (e.g. an LDR with a 10 kOhm resistor as a divider) on A0.
//
//     left motor    PWM pin 5, direction pin 4       (direction LOW = forward)
//     right motor   PWM pin 6, direction pin 7
//     light sensor  A0                               (analogRead: 0..1023)
//
// The board resets when the port opens; it then sends its hello and its first sense. Each line
// {"act":[l,r]} (speeds in [-1, 1]) drives the motors and is answered by {"sense":[<light>]};
// {"stop":true} stops them, no answer. A line longer than LINE_BYTES bytes is dropped up to its
// newline, and so is one it does not understand. No byte for WATCHDOG_MS: the motors stop.
// No dynamic allocation, no JSON library: strstr and strtod are enough.
//
// examples/robots/fake_arduino.py imitates this sketch byte for byte for the tests (which read
// HELLO_JSON, SENSE_PREFIX, SENSE_SUFFIX and LINE_BYTES from this file): keep the two in step.

#include <stdlib.h>
#include <string.h>
#include <math.h>

#define LEFT_PWM 5
#define LEFT_DIR 4
#define RIGHT_PWM 6
#define RIGHT_DIR 7
#define LIGHT_PIN A0

#define BAUD 115200
#define LINE_BYTES 96
#define WATCHDOG_MS 500
#define HELLO_JSON "{\"fido\":1,\"name\":\"arduino\",\"watchdog_ms\":500,\"sensors\":[{\"name\":\"light\",\"min\":0,\"max\":1023}],\"actuators\":[{\"name\":\"left\",\"min\":-1,\"max\":1,\"stop\":0},{\"name\":\"right\",\"min\":-1,\"max\":1,\"stop\":0}]}"
#define SENSE_PREFIX "{\"sense\":["
#define SENSE_SUFFIX "]}\n"

static char line[LINE_BYTES + 1];  // the line being received, NUL-terminated when complete
static uint8_t lineLen = 0;
static bool overflow = false;      // the current line is too long: drop it at its newline
static unsigned long lastByteMs = 0;
static bool moving = false;

// Drive one motor: v in [-1, 1], the sign picks the direction, |v| the PWM duty.
static void setMotor(uint8_t pwmPin, uint8_t dirPin, double v) {
  if (v != v) v = 0;               // NaN
  if (v > 1) v = 1;
  if (v < -1) v = -1;
  digitalWrite(dirPin, v < 0 ? HIGH : LOW);
  analogWrite(pwmPin, (int)(fabs(v) * 255.0 + 0.5));
}

static void stopMotors() {
  setMotor(LEFT_PWM, LEFT_DIR, 0);
  setMotor(RIGHT_PWM, RIGHT_DIR, 0);
  moving = false;
}

static void sendSense() {
  Serial.print(F(SENSE_PREFIX));
  Serial.print(analogRead(LIGHT_PIN));
  Serial.print(F(SENSE_SUFFIX));
}

// {"act":[a,b]}: find "act", then '[', then two numbers separated by a comma.
static bool parseAct(const char *s, double *a, double *b) {
  const char *p = strstr(s, "\"act\"");
  if (p == NULL) return false;
  p = strchr(p, '[');
  if (p == NULL) return false;
  char *end;
  *a = strtod(p + 1, &end);        // strtod skips leading spaces
  if (end == p + 1) return false;
  p = end;
  while (*p == ' ') p++;
  if (*p != ',') return false;
  *b = strtod(p + 1, &end);
  return end != p + 1;
}

static void handleLine(const char *s) {
  double a, b;
  if (parseAct(s, &a, &b)) {
    setMotor(LEFT_PWM, LEFT_DIR, a);
    setMotor(RIGHT_PWM, RIGHT_DIR, b);
    moving = true;
    sendSense();                   // exactly one answer per act
  } else if (strstr(s, "\"stop\"") != NULL) {
    stopMotors();                  // no answer
  }                                // anything else: ignored
}

void setup() {
  pinMode(LEFT_PWM, OUTPUT);
  pinMode(LEFT_DIR, OUTPUT);
  pinMode(RIGHT_PWM, OUTPUT);
  pinMode(RIGHT_DIR, OUTPUT);
  stopMotors();
  Serial.begin(BAUD);
  delay(100);
  Serial.print(F(HELLO_JSON "\n"));
  sendSense();
  lastByteMs = millis();
}

void loop() {
  while (Serial.available() > 0) {
    char c = (char)Serial.read();
    lastByteMs = millis();
    if (c == '\n') {
      if (!overflow) {
        line[lineLen] = '\0';
        handleLine(line);
      }
      lineLen = 0;
      overflow = false;
    } else if (c == '\r') {
      // ignored: a \r before the \n is allowed
    } else if (lineLen < LINE_BYTES) {
      line[lineLen++] = c;
    } else {
      overflow = true;
    }
  }
  if (moving && millis() - lastByteMs >= WATCHDOG_MS) stopMotors();   // the dead-man switch
}
