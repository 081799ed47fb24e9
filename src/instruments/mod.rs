pub mod vertical_gyro;
