#version 120

uniform sampler2D imageSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = vec4(dot(texture2D(imageSampler, v_TEXCOORD0).xyz, vec3(0.300000011920928955078125, 0.589999973773956298828125, 0.10999999940395355224609375)), 0.0, 0.0, 1.0);
}

